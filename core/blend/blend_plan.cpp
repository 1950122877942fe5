// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the per-pair preparation of a blend.
#include "core/blend/blend_plan.h"

#include <algorithm>
#include <functional>
#include <set>
#include <tuple>

#include "core/blend/geometry_util.h"
#include "core/common/errors.h"
#include "core/graph/validate.h"

namespace topomorph {
namespace {

void require_valid(const StructureGraph& g, const char* role) {
  const auto issues = validate(g);
  if (!issues.empty())
    throw InvalidInput(std::string("blend ") + role + " '" + g.name + "' is not a valid graph: " + issues.front().text());
}

std::size_t controls_in(const PartGeometry& g) { return detail::controls_of(g).size(); }

// Query / reference samples of every part of a graph (the filters' point sets).
void filter_samples(const StructureGraph& g, std::vector<Vec3>& queries, std::vector<Vec3>& references) {
  for (const Part& p : g.parts) {
    const bool curve = p.is_curve();
    for (const Vec3& x : detail::sample(p.geometry, curve ? kFilterQueryCurve : kFilterQuerySheet)) queries.push_back(x);
    for (const Vec3& x : detail::sample(p.geometry, curve ? kFilterReferenceCurve : kFilterReferenceSheet))
      references.push_back(x);
  }
}

int kind_class(BlendOpKind k) {
  if (k == BlendOpKind::Shrink) return 0;
  if (k == BlendOpKind::Grow) return 2;
  return 1;
}

// True when `to` is reachable from `from` over the dependency arcs.
bool reaches(const std::vector<OpDependency>& deps, BlendOpId from, BlendOpId to) {
  std::vector<BlendOpId> stack{from};
  std::set<BlendOpId> seen;
  while (!stack.empty()) {
    const BlendOpId x = stack.back();
    stack.pop_back();
    if (x == to) return true;
    if (!seen.insert(x).second) continue;
    for (const OpDependency& d : deps)
      if (d.first == x) stack.push_back(d.then);
  }
  return false;
}

}  // namespace

BlendPlan::BlendPlan(const StructureGraph& source, const StructureGraph& target, const Correspondence& correspondence,
                     const BlendPlanOptions& options)
    : source_(source), target_input_(target), correspondence_(correspondence), options_(options) {
  require_valid(source_, "source");
  require_valid(target_input_, "target");
  check_correspondence(source_, target_input_, correspondence_);
  frame_ = align_target_frame(source_, target_input_, correspondence_, options_.align_turns);
  target_ = target_input_;
  target_.transform(frame_.target_to_source);
  graph_ = build_augmented_graph(source_, target_, correspondence_);
  const std::size_t n = graph_.nodes.size();

  edges_of_.resize(n);
  for (BlendEdgeId e : graph_.edges.ids()) {
    edges_of_[graph_.edges[e].a].push_back(e);
    edges_of_[graph_.edges[e].b].push_back(e);
  }

  seeds_ = find_null_seeds(graph_, source_, target_);
  seed_index_.resize(n, -1);
  for (std::size_t i = 0; i < seeds_.size(); ++i) {
    const NullSeed& s = seeds_[i];
    seed_index_[s.node] = static_cast<int>(i);
    AugmentedNode& node = graph_.nodes[s.node];
    AlignedPartPair pair;
    if (node.role == NodeRole::Grow) {
      pair.source = detail::collapsed(*node.after, s.seed_position);
      pair.target = *node.after;
    } else {
      pair.source = *node.before;
      pair.target = detail::collapsed(*node.before, s.seed_position);
    }
    node.pair = std::move(pair);
  }

  morphs_.resize(n);
  for (BlendNodeId id : graph_.nodes.ids()) {
    const AugmentedNode& node = graph_.nodes[id];
    if (is_blended_role(node.role)) morphs_[id] = encode_morph(*node.pair);
  }

  ops_ = build_blend_ops(graph_, source_, target_);
  op_of_.resize(n);
  for (BlendOpId op : ops_.ids())
    for (BlendNodeId node : ops_[op].nodes) op_of_[node] = op;

  // Seed dependencies, skipping any that would close a cycle (then the later op's seed may be
  // absent for part of its run; the filters judge the outcome).
  for (const NullSeed& s : seeds_) {
    if (s.kind != SeedKind::OnePoint || !s.dependency) continue;
    const BlendOpId own = op_of_[s.node], seed = op_of_[s.seed];
    if (own == seed) continue;
    const OpDependency d = *s.dependency == SeedDependency::AfterSeedDone ? OpDependency{seed, own} : OpDependency{own, seed};
    if (std::find(dependencies_.begin(), dependencies_.end(), d) != dependencies_.end()) continue;
    if (reaches(dependencies_, d.then, d.first)) continue;
    dependencies_.push_back(d);
  }

  // Default schedule preference (the code's Scheduler::order): shrink → morph → grow; sheets before
  // curves; descending valence; then node order.
  std::vector<BlendOpId> by_preference = ops_.ids();
  std::sort(by_preference.begin(), by_preference.end(), [&](BlendOpId a, BlendOpId b) {
    const BlendOp& x = ops_[a];
    const BlendOp& y = ops_[b];
    return std::make_tuple(kind_class(x.kind), !x.has_sheet, -static_cast<long>(x.valence), x.nodes.front()) <
           std::make_tuple(kind_class(y.kind), !y.has_sheet, -static_cast<long>(y.valence), y.nodes.front());
  });
  default_rank_.resize(ops_.size());
  for (std::size_t i = 0; i < by_preference.size(); ++i) default_rank_[by_preference[i]] = i;

  // Crossing contacts whose slide path exists over the other Morph nodes (source geometry).
  crossing_of_edge_.resize(graph_.edges.size(), -1);
  for (const CrossingContact& c : graph_.crossings) {
    std::vector<bool> allowed(n, false);
    for (BlendNodeId id : graph_.nodes.ids()) allowed[id.index()] = graph_.nodes[id].role == NodeRole::Morph && id != c.owner;
    const AugmentedEdge& es = graph_.edges[c.source_edge];
    const AugmentedEdge& et = graph_.edges[c.target_edge];
    const BlendNodeId from = es.other(c.owner), to = et.other(c.owner);
    const PartCoord from_at = es.a == from ? es.source.common_a : es.source.common_b;
    const PartCoord to_at = et.a == to ? et.target.common_a : et.target.common_b;
    auto path = find_structure_path(graph_, true, {from, from_at}, {to, to_at}, allowed, options_.paths);
    if (!path) continue;
    crossing_of_edge_[c.source_edge] = crossing_of_edge_[c.target_edge] = static_cast<int>(crossings_.size());
    crossings_.push_back(c);
    crossing_paths_.push_back(std::move(*path));
  }

  // Relink roots: blended nodes first; then parts in no symmetry group (they lie on the mirror plane
  // of a symmetric shape, so the breadth-first placement spreads symmetrically from them); then the
  // most edges, sheets, the largest.
  root_preference_ = graph_.nodes.ids();
  const auto root_key = [&](BlendNodeId id) {
    const AugmentedNode& node = graph_.nodes[id];
    const bool null_node = node.role == NodeRole::Grow || node.role == NodeRole::Shrink;
    const bool grouped = (node.source_part.is_valid() && source_.group_of(node.source_part)) ||
                         (node.target_part.is_valid() && target_.group_of(node.target_part));
    const bool sheet = (node.before && !detail::is_curve(*node.before)) || (node.after && !detail::is_curve(*node.after));
    const PartGeometry& g = node.before ? *node.before : *node.after;
    return std::make_tuple(null_node, grouped, -static_cast<long>(edges_of_[id].size()), !sheet,
                           -detail::diagonal(detail::controls_of(g)), id.value);
  };
  std::sort(root_preference_.begin(), root_preference_.end(),
            [&](BlendNodeId a, BlendNodeId b) { return root_key(a) < root_key(b); });
  root_rank_.resize(n);
  for (std::size_t i = 0; i < root_preference_.size(); ++i) root_rank_[root_preference_[i]] = i;

  source_curve_.resize(n, 1);
  target_curve_.resize(n, 1);
  max_controls_.resize(n, 0);
  max_extent_.resize(n, 0.0);
  for (BlendNodeId id : graph_.nodes.ids()) {
    const AugmentedNode& node = graph_.nodes[id];
    if (node.source_part.is_valid()) source_curve_[id] = source_.parts[node.source_part].is_curve() ? 1 : 0;
    if (node.target_part.is_valid()) target_curve_[id] = target_.parts[node.target_part].is_curve() ? 1 : 0;
    std::size_t m = 0;
    if (node.before) m = std::max(m, controls_in(*node.before));
    if (node.after) m = std::max(m, controls_in(*node.after));
    if (node.pair) m = std::max({m, controls_in(node.pair->source), controls_in(node.pair->target)});
    max_controls_[id] = m;
    double extent = 0.0;
    if (node.before) extent = std::max(extent, detail::diagonal(detail::controls_of(*node.before)));
    if (node.after) extent = std::max(extent, detail::diagonal(detail::controls_of(*node.after)));
    max_extent_[id] = extent;
  }

  scale_ = 0.5 * (source_.bounding_box().diagonal().norm() + target_.bounding_box().diagonal().norm());
  if (!(scale_ > 1e-12))
    throw InvalidInput("blend: source '" + source_.name + "' and target '" + target_.name + "' have no extent");
  source_floor_ = source_.bounding_box().min().z();
  target_floor_ = target_.bounding_box().min().z();

  {
    std::vector<Vec3> q, r;
    filter_samples(source_, q, r);
    global_symmetry_.source = detail::best_vertical_mirror(q, r);
    q.clear();
    r.clear();
    filter_samples(target_, q, r);
    global_symmetry_.target = detail::best_vertical_mirror(q, r);
    const double limit = options_.thresholds.symmetric_input * scale_;
    global_symmetry_.both_symmetric = global_symmetry_.source.deviation < limit && global_symmetry_.target.deviation < limit;
  }

  // Groups to re-check: reflection and rotation groups of each input, through the nodes holding
  // their members in that input's pure state.
  for (int side = 0; side < 2; ++side) {
    const bool from_source = side == 0;
    const StructureGraph& input = from_source ? source_ : target_;
    const StructureGraph& other = from_source ? target_ : source_;
    for (const SymmetryGroup& g : input.groups) {
      const bool rotation = g.kind == SymmetryKind::Rotation && g.members.size() >= 3;
      const bool reflection = g.kind == SymmetryKind::Reflection && g.members.size() == 2;
      if (!rotation && !reflection) continue;
      GroupCheck check;
      check.from_source = from_source;
      check.kind = g.kind;
      bool complete = true;
      std::set<GroupId> other_groups;
      std::set<PartId> other_parts;
      bool other_missing = false;
      for (PartId p : g.members) {
        BlendNodeId holder;
        if (from_source) {
          holder = graph_.node_of_source_part[p];
        } else {
          for (BlendNodeId c : graph_.nodes_of_target_part[p])
            if (graph_.nodes[c].role != NodeRole::MergePiece) holder = c;
        }
        if (!holder.is_valid()) {
          complete = false;
          break;
        }
        check.members.push_back(holder);
        const AugmentedNode& node = graph_.nodes[holder];
        const PartId counterpart = from_source ? node.target_part : node.source_part;
        if (!counterpart.is_valid()) {
          other_missing = true;
          continue;
        }
        other_parts.insert(counterpart);
        const auto og = other.group_of(counterpart);
        other_groups.insert(og ? *og : GroupId());
      }
      if (!complete) continue;
      // The symmetry carries over when the members map one to one onto exactly one group of the
      // same size on the other input, or all onto one part (clones of a split, pieces of a merge).
      const bool one_to_one = other_parts.size() == g.members.size();
      const bool one_group = other_groups.size() == 1 && other_groups.begin()->is_valid() && one_to_one &&
                             other.groups[*other_groups.begin()].members.size() == g.members.size();
      const bool clones = other_parts.size() == 1;
      check.persists = !other_missing && (one_group || clones);
      std::vector<std::vector<Vec3>> q, r;
      for (PartId p : g.members) {
        const Part& part = input.parts[p];
        q.push_back(detail::sample(part.geometry, part.is_curve() ? kFilterQueryCurve : kFilterQuerySheet));
        r.push_back(detail::sample(part.geometry, part.is_curve() ? kFilterReferenceCurve : kFilterReferenceSheet));
      }
      const std::vector<std::span<const Vec3>> qs(q.begin(), q.end()), rs(r.begin(), r.end());
      const double d = reflection ? detail::reflection_deviation(qs[0], rs[0], qs[1], rs[1]) : detail::rotation_deviation(qs, rs);
      check.input_deviation = d / scale_;
      if (check.input_deviation > options_.thresholds.group_symmetry) continue;
      group_checks_.push_back(std::move(check));
    }
  }
  build_basis_tables();
}

void BlendPlan::build_basis_tables() {
  std::set<std::size_t> counts;
  for (const AugmentedNode& node : graph_.nodes) {
    const auto add = [&](const PartGeometry& g) {
      if (detail::is_curve(g)) {
        counts.insert(std::get<BSplineCurve>(g).control_count());
      } else {
        counts.insert(std::get<BSplineSheet>(g).count_u());
        counts.insert(std::get<BSplineSheet>(g).count_v());
      }
    };
    if (node.before) add(*node.before);
    if (node.after) add(*node.after);
    if (node.pair) {
      add(node.pair->source);
      add(node.pair->target);
    }
  }
  for (std::size_t c : counts)
    for (std::size_t e : {kFilterQueryCurve, kFilterQuerySheet, kFilterReferenceCurve, kFilterReferenceSheet}) {
      std::vector<BasisAtParameter> table(e);
      for (std::size_t j = 0; j < e; ++j)
        table[j] = clamped_basis(c, e > 1 ? static_cast<double>(j) / static_cast<double>(e - 1) : 0.5);
      basis_tables_.emplace(std::make_pair(c, e), std::move(table));
    }
}

const std::vector<BasisAtParameter>* BlendPlan::basis_table(std::size_t controls, std::size_t samples) const {
  const auto it = basis_tables_.find({controls, samples});
  return it == basis_tables_.end() ? nullptr : &it->second;
}

const NullSeed* BlendPlan::seed_of(BlendNodeId n) const {
  const int i = seed_index_[n];
  return i < 0 ? nullptr : &seeds_[static_cast<std::size_t>(i)];
}

std::shared_ptr<const BlendPlan> prepare_blend(const StructureGraph& source, const StructureGraph& target,
                                               const Correspondence& correspondence, const BlendPlanOptions& options) {
  return std::make_shared<const BlendPlan>(source, target, correspondence, options);
}

}  // namespace topomorph
