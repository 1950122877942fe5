// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: evaluation of one order of one plan (thesis §4.4.5).
#include "core/blend/blend_evaluator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

#include "core/blend/blend_order.h"
#include "core/blend/geometry_util.h"
#include "core/common/errors.h"

namespace topomorph::detail {
namespace {

constexpr double kTiny = 1e-12;
constexpr std::size_t kUnsampled = std::numeric_limits<std::size_t>::max();
// A relinked part counts as touching a neighbour within this fraction of ℓ.
constexpr double kTouch = 0.01;

PartCoord lerp(PartCoord a, PartCoord b, double t) { return {(1.0 - t) * a.u + t * b.u, (1.0 - t) * a.v + t * b.v}; }

PartCoord clamp_coord(PartCoord c) { return {std::clamp(c.u, 0.0, 1.0), std::clamp(c.v, 0.0, 1.0)}; }

const PartCoord& middle(const std::vector<PartCoord>& list) { return list[list.size() / 2]; }

void load_geometry(const PartGeometry& g, std::vector<Vec3>& controls, std::size_t& nu, std::size_t& nv) {
  const std::vector<Vec3>& src = controls_of(g);
  controls.assign(src.begin(), src.end());
  if (is_curve(g)) {
    nu = src.size();
    nv = 1;
  } else {
    nu = std::get<BSplineSheet>(g).count_u();
    nv = std::get<BSplineSheet>(g).count_v();
  }
}

// Similarity x ↦ q1 + s·R·(x − p1) taking p1 → p2 onto q1 → q2, or nullopt when degenerate or the
// scale leaves [min_scale, max_scale].
std::optional<Affine3> similarity(const Vec3& p1, const Vec3& p2, const Vec3& q1, const Vec3& q2, double min_scale,
                                  double max_scale) {
  const Vec3 v = p2 - p1, w = q2 - q1;
  const double lv = v.norm(), lw = w.norm();
  if (lv < 1e-9 || lw < 1e-9) return std::nullopt;
  const double s = lw / lv;
  if (s < min_scale || s > max_scale) return std::nullopt;
  Affine3 map = Affine3::Identity();
  map.linear() = s * minimal_rotation(v / lv, w / lw);
  map.translation() = q1 - map.linear() * p1;
  return map;
}

Affine3 translation(const Vec3& d) {
  Affine3 map = Affine3::Identity();
  map.translation() = d;
  return map;
}

}  // namespace

BlendEvaluator::BlendEvaluator(const BlendPlan& plan, const BlendOrder& order, BlendAnchor anchor)
    : plan_(plan), anchor_(anchor) {
  check_order(plan, order);
  const std::size_t nops = plan.ops().size();
  start_.resize(nops, std::numeric_limits<double>::infinity());
  scheduled_.resize(nops, 0);
  op_t_.resize(nops, 0.0);
  slots_ = static_cast<double>(std::max<std::size_t>(1, order.slots.size()));
  for (std::size_t k = 0; k < order.slots.size(); ++k)
    for (BlendOpId op : order.slots[k]) {
      start_[op] = static_cast<double>(k);
      scheduled_[op] = 1;
    }
  const std::size_t n = plan.graph().nodes.size();
  lt_.assign(n, 0.0);
  mode_.assign(n, NodeMode::Absent);
  ghost_.assign(n, 0);
  geometry_.resize(n);
  for (BlendNodeId id : plan.graph().nodes.ids()) geometry_[id.index()].controls.reserve(plan.max_controls(id));
  placed_.assign(n, 0);
  phase_key_.assign(nops, 0);
  query_begin_.assign(n, 0);
  query_count_.assign(n, 0);
  reference_begin_.assign(n, 0);
  reference_count_.assign(n, kUnsampled);
  queries_.reserve(n * std::max(kFilterQueryCurve, kFilterQuerySheet * kFilterQuerySheet));
  references_.reserve(n * std::max(kFilterReferenceCurve, kFilterReferenceSheet * kFilterReferenceSheet));
}

void BlendEvaluator::set_times(double t) {
  if (!(t >= 0.0 && t <= 1.0)) throw InvalidInput("blend time t = " + std::to_string(t) + " is outside [0, 1]");
  t_ = t;
  for (BlendOpId op : plan_.ops().ids()) {
    double local = 0.0;
    if (scheduled_[op]) local = std::clamp(t * slots_ - start_[op], 0.0, 1.0);
    op_t_[op] = local;
    phase_key_[op.index()] = local <= 0.0 ? 0 : (local >= 1.0 ? 2 : 1);
  }
  const AugmentedGraph& g = plan_.graph();
  for (BlendNodeId id : g.nodes.ids()) {
    const double lt = op_t_[plan_.op_of(id)];
    lt_[id.index()] = lt;
    const AugmentedNode& node = g.nodes[id];
    NodeMode m = NodeMode::Blend;
    switch (node.role) {
      case NodeRole::Morph:
        m = lt <= 0.0 ? NodeMode::Before : (lt >= 1.0 ? NodeMode::After : NodeMode::Blend);
        break;
      case NodeRole::SplitSource:
        m = lt <= 0.0 ? NodeMode::Before : NodeMode::Absent;
        break;
      case NodeRole::SplitPiece:
        m = lt <= 0.0 ? NodeMode::Absent : (lt >= 1.0 ? NodeMode::After : NodeMode::Blend);
        break;
      case NodeRole::MergePiece:
        m = lt >= 1.0 ? NodeMode::Absent : (lt <= 0.0 ? NodeMode::Before : NodeMode::Blend);
        break;
      case NodeRole::MergeTarget:
        m = lt >= 1.0 ? NodeMode::After : NodeMode::Absent;
        break;
      case NodeRole::Grow:
        m = lt <= 0.0 ? NodeMode::Absent : (lt >= 1.0 ? NodeMode::After : NodeMode::Blend);
        break;
      case NodeRole::Shrink:
        m = lt >= 1.0 ? NodeMode::Absent : (lt <= 0.0 ? NodeMode::Before : NodeMode::Blend);
        break;
    }
    mode_[id.index()] = m;
    ghost_[id.index()] = node.role == NodeRole::Shrink && m == NodeMode::Absent ? 1 : 0;
  }
}

bool BlendEvaluator::floating(BlendNodeId n) const {
  if (ghost_[n.index()]) return true;
  const NodeRole r = plan_.graph().nodes[n].role;
  return mode_[n.index()] == NodeMode::Blend && (r == NodeRole::Grow || r == NodeRole::Shrink);
}

void BlendEvaluator::intrinsic(BlendNodeId n) {
  const AugmentedNode& node = plan_.graph().nodes[n];
  NodeGeometry& g = geometry_[n.index()];
  g.placement = Affine3::Identity();
  const NodeMode m = mode_[n.index()];
  if (m == NodeMode::Before) {
    load_geometry(*node.before, g.controls, g.count_u, g.count_v);
    return;
  }
  if (m == NodeMode::After) {
    load_geometry(*node.after, g.controls, g.count_u, g.count_v);
    return;
  }
  const double lt = ghost_[n.index()] ? 1.0 : lt_[n.index()];
  if (is_blended_role(node.role)) {
    load_geometry(node.pair->source, g.controls, g.count_u, g.count_v);
    morph_controls(*plan_.morph_of(n), lt, g.controls);
    return;
  }
  // Grow / Shrink: the pure geometry folded by the growth g ∈ (0, 1).
  const bool grow = node.role == NodeRole::Grow;
  const PartGeometry& own = grow ? *node.after : *node.before;
  load_geometry(own, g.controls, g.count_u, g.count_v);
  const double growth = grow ? lt : 1.0 - lt;
  const NullSeed* seed = plan_.seed_of(n);
  if (seed->kind == SeedKind::TwoHandles) return;  // placed and scaled by its handles in relink
  const Vec3 p = seed->kind == SeedKind::OnePoint ? point(n, seed->self_at) : control_centroid(g.controls);
  fold_controls(g.controls, p, growth, g.controls);
  g.placement = translation(p) * Eigen::Scaling(growth) * translation(-p);
}

PartCoord BlendEvaluator::from_common(BlendNodeId n, PartCoord c) const {
  const AugmentedNode& node = plan_.graph().nodes[n];
  const NodeMode m = mode_[n.index()];
  if (m == NodeMode::Blend || !node.pair) return c;
  if (m == NodeMode::Before) return node.pair->source_map.to_input(c, plan_.source_input_is_curve(n));
  return node.pair->target_map.to_input(c, plan_.target_input_is_curve(n));
}

bool BlendEvaluator::crossing_owner_sliding(BlendNodeId n, int* crossing) const {
  if (mode_[n.index()] != NodeMode::Blend) return false;
  for (BlendEdgeId e : plan_.edges_of(n)) {
    const int c = plan_.crossing_of(e);
    if (c >= 0 && plan_.crossings()[static_cast<std::size_t>(c)].owner == n) {
      if (crossing) *crossing = c;
      return true;
    }
  }
  return false;
}

bool BlendEvaluator::active(BlendEdgeId eid) const {
  const AugmentedEdge& e = plan_.graph().edges[eid];
  if (!present(e.a) || !present(e.b) || floating(e.a) || floating(e.b)) return false;
  const int c = plan_.crossing_of(eid);
  if (c >= 0) {
    const CrossingContact& x = plan_.crossings()[static_cast<std::size_t>(c)];
    const NodeMode owner = mode_[x.owner.index()];
    return eid == x.source_edge ? owner == NodeMode::Before : owner == NodeMode::After;
  }
  const NodeMode ma = mode_[e.a.index()], mb = mode_[e.b.index()];
  switch (e.life) {
    case EdgeLife::Shared:
      return true;
    case EdgeLife::SourceOnly:
      return ma == NodeMode::Before || mb == NodeMode::Before;
    case EdgeLife::TargetOnly:
      return ma == NodeMode::After || mb == NodeMode::After;
  }
  return false;
}

bool BlendEvaluator::hang_edge(BlendEdgeId eid, BlendNodeId* floating_end) const {
  const AugmentedEdge& e = plan_.graph().edges[eid];
  const bool fa = floating(e.a), fb = floating(e.b);
  if (fa == fb) return false;
  const BlendNodeId f = fa ? e.a : e.b;
  if (!present(e.other(f)) || !(present(f) || ghost_[f.index()])) return false;
  const bool shrink = plan_.graph().nodes[f].role == NodeRole::Shrink;
  if (!(shrink ? e.source.present : e.target.present)) return false;
  if (floating_end) *floating_end = f;
  return true;
}

PartCoord BlendEvaluator::hang_coord(BlendEdgeId eid, BlendNodeId n) const {
  const AugmentedEdge& e = plan_.graph().edges[eid];
  const BlendNodeId f = floating(e.a) ? e.a : e.b;
  const bool source_side = plan_.graph().nodes[f].role == NodeRole::Shrink;
  const EdgeSide& side = source_side ? e.source : e.target;
  const bool on_a = e.a == n;
  if (n == f) return on_a ? side.common_a : side.common_b;
  const NodeMode m = mode_[n.index()];
  if ((source_side && m == NodeMode::Before) || (!source_side && m == NodeMode::After))
    return middle(on_a ? side.on_a : side.on_b);
  return from_common(n, on_a ? side.common_a : side.common_b);
}

PartCoord BlendEvaluator::coord(BlendEdgeId eid, BlendNodeId n) const {
  const AugmentedEdge& e = plan_.graph().edges[eid];
  const bool on_a = e.a == n;
  const auto common = [&](const EdgeSide& s) { return on_a ? s.common_a : s.common_b; };
  const auto input = [&](const EdgeSide& s) { return middle(on_a ? s.on_a : s.on_b); };
  const NodeMode m = mode_[n.index()];
  switch (e.life) {
    case EdgeLife::Shared: {
      // Where the other part attaches on this one moves with the other part's op: a part that has
      // not moved yet stays where it was attached on its neighbour's new shape (the same relative
      // place), and slides to its target place while it moves (thesis §4.4.5: contact positions
      // interpolated along the parts).
      const double w = lt_[e.other(n).index()];
      if (w <= 0.0 && m == NodeMode::Before) return input(e.source);
      if (w >= 1.0 && m == NodeMode::After) return input(e.target);
      return from_common(n, lerp(common(e.source), common(e.target), w));
    }
    case EdgeLife::SourceOnly:
      if (m == NodeMode::Before) return input(e.source);
      return from_common(n, common(e.source));
    case EdgeLife::TargetOnly:
      if (m == NodeMode::After) return input(e.target);
      return from_common(n, common(e.target));
  }
  return {};
}

Vec3 BlendEvaluator::delta(BlendEdgeId eid) const {
  const AugmentedEdge& e = plan_.graph().edges[eid];
  if (e.life == EdgeLife::SourceOnly) return e.source.delta;
  if (e.life == EdgeLife::TargetOnly) return e.target.delta;
  // The offset moves with the first of the two ends to move (the code's blendDeltas follows the
  // unfinished end): once either end reached its target shape, the pair is placed as in the target.
  const double alpha = std::max(lt_[e.a.index()], lt_[e.b.index()]);
  return (1.0 - alpha) * e.source.delta + alpha * e.target.delta;
}

Vec3 BlendEvaluator::point(BlendNodeId n, PartCoord c) const {
  const NodeGeometry& g = geometry_[n.index()];
  return grid_point(g.controls, g.count_u, g.count_v, c);
}

Vec3 BlendEvaluator::path_point(const StructurePath& path, double s, NodePoint* nearest) const {
  const auto [i, w] = path.locate(s);
  const std::size_t j = std::min(i + 1, path.points.size() - 1);
  const NodePoint& a = path.points[i];
  const NodePoint& b = path.points[j];
  if (a.node == b.node) {
    // Along one part: the point at the interpolated coordinate, on its surface.
    const NodePoint on{a.node, lerp(a.at, b.at, w)};
    if (nearest) *nearest = on;
    return point(on.node, from_common(on.node, on.at));
  }
  const Vec3 pa = point(a.node, from_common(a.node, a.at));
  const Vec3 pb = point(b.node, from_common(b.node, b.at));
  if (nearest) *nearest = w < 0.5 ? a : b;
  return (1.0 - w) * pa + w * pb;
}

void BlendEvaluator::translate(BlendNodeId n, const Vec3& d) {
  NodeGeometry& g = geometry_[n.index()];
  for (Vec3& x : g.controls) x += d;
  g.placement.pretranslate(d);
}

void BlendEvaluator::apply(BlendNodeId n, const Affine3& map) {
  NodeGeometry& g = geometry_[n.index()];
  for (Vec3& x : g.controls) x = map * x;
  g.placement = map * g.placement;
}

void BlendEvaluator::rebuild_schedule() {
  const AugmentedGraph& g = plan_.graph();
  const std::size_t n = g.nodes.size();
  schedule_.clear();
  std::vector<std::uint8_t> visited(n, 0);
  hanging_.assign(n, 0);
  const auto bfs_from = [&](std::vector<BlendNodeId>& frontier, std::uint8_t hanging) {
    for (std::size_t head = 0; head < frontier.size(); ++head) {
      const BlendNodeId x = frontier[head];
      neighbours_.clear();
      for (BlendEdgeId e : plan_.edges_of(x)) {
        if (!active(e)) continue;
        const BlendNodeId y = g.edges[e].other(x);
        if (!visited[y.index()]) neighbours_.push_back(y);
      }
      int c = -1;
      if (crossing_owner_sliding(x, &c)) {
        const CrossingContact& cc = plan_.crossings()[static_cast<std::size_t>(c)];
        for (BlendEdgeId e : {cc.source_edge, cc.target_edge}) {
          const BlendNodeId y = g.edges[e].other(x);
          if (!visited[y.index()]) neighbours_.push_back(y);
        }
      }
      // Sliding owners are reached from the parts their contact runs over.
      for (const CrossingContact& cc : plan_.crossings()) {
        if (cc.owner == x || visited[cc.owner.index()] || !crossing_owner_sliding(cc.owner, nullptr)) continue;
        if (g.edges[cc.source_edge].other(cc.owner) == x || g.edges[cc.target_edge].other(cc.owner) == x)
          neighbours_.push_back(cc.owner);
      }
      std::sort(neighbours_.begin(), neighbours_.end(),
                [&](BlendNodeId a, BlendNodeId b) { return plan_.root_rank(a) < plan_.root_rank(b); });
      for (BlendNodeId y : neighbours_) {
        if (visited[y.index()] || floating(y)) continue;
        visited[y.index()] = 1;
        hanging_[y.index()] = hanging;
        schedule_.push_back({y, false, hanging != 0});
        frontier.push_back(y);
      }
    }
  };
  const auto add_root = [&](BlendNodeId x) {
    visited[x.index()] = 1;
    schedule_.push_back({x, true, false});
  };
  bool any_not_source = false, any_not_target = false;
  for (BlendNodeId x : g.nodes.ids()) {
    if (!present(x)) continue;
    any_not_source = any_not_source || mode_[x.index()] != NodeMode::Before;
    any_not_target = any_not_target || mode_[x.index()] != NodeMode::After;
  }
  const bool mixed = any_not_source && any_not_target;
  frontier_.clear();
  if (anchor_ == BlendAnchor::Pinned) {
    for (BlendNodeId x : plan_.root_preference()) {
      if (!present(x) || floating(x) || scheduled_[plan_.op_of(x)]) continue;
      add_root(x);
      frontier_.push_back(x);
    }
    bfs_from(frontier_, 0);
  }
  // The structure from its roots; growing / shrinking parts once their seed is placed; parts
  // reachable only through such a part hang from it; a new root only when nothing else is left.
  if (anchor_ != BlendAnchor::Pinned)
    for (BlendNodeId x : plan_.root_preference())
      if (present(x) && !floating(x)) {
        add_root(x);
        frontier_.clear();
        frontier_.push_back(x);
        bfs_from(frontier_, 0);
        break;
      }
  for (;;) {
    bool progress = true;
    while (progress) {
      progress = false;
      for (BlendNodeId x : g.nodes.ids()) {
        if (!floating(x) || visited[x.index()]) continue;
        const NullSeed* seed = plan_.seed_of(x);
        if (seed->kind == SeedKind::OnePoint && (!present(seed->seed) || !visited[seed->seed.index()])) continue;
        visited[x.index()] = 1;
        schedule_.push_back({x, false, false});
        progress = true;
      }
      for (BlendNodeId x : plan_.root_preference()) {
        if (!present(x) || floating(x) || visited[x.index()]) continue;
        bool hangs = false;
        for (BlendEdgeId e : plan_.edges_of(x)) {
          BlendNodeId f;
          // A finished shrink holds only parts still on their way (never a part in its target state,
          // so t = 1 is the target).
          if (hang_edge(e, &f) && visited[f.index()] && (present(f) || mode_[x.index()] != NodeMode::After)) hangs = true;
        }
        if (!hangs) continue;
        visited[x.index()] = 1;
        hanging_[x.index()] = 1;
        schedule_.push_back({x, false, true});
        frontier_.clear();
        frontier_.push_back(x);
        bfs_from(frontier_, 1);
        progress = true;
      }
    }
    // A part set cut off mid-blend (its neighbours on one input are not there yet, or no longer)
    // stays attached through its edges of either input to the placed structure. Only mid-blend:
    // when every part is in its source (or every part in its target) state, separate components keep
    // their own placement, so t = 0 and t = 1 stay exact for inputs of several components.
    bool attached = false;
    for (BlendNodeId x : plan_.root_preference()) {
      if (!present(x) || floating(x) || visited[x.index()]) continue;
      bool reaches_placed = false;
      for (BlendEdgeId e : plan_.edges_of(x)) {
        const BlendNodeId y = g.edges[e].other(x);
        reaches_placed = reaches_placed || (present(y) && !floating(y) && visited[y.index()] && !active(e));
      }
      if (!reaches_placed) continue;
      if (!mixed) continue;
      visited[x.index()] = 1;
      hanging_[x.index()] = 2;
      schedule_.push_back({x, false, true});
      frontier_.clear();
      frontier_.push_back(x);
      bfs_from(frontier_, 2);
      attached = true;
      break;
    }
    if (attached) continue;
    BlendNodeId root;
    for (BlendNodeId x : plan_.root_preference())
      if (present(x) && !floating(x) && !visited[x.index()]) {
        root = x;
        break;
      }
    if (!root.is_valid()) break;
    add_root(root);
    frontier_.clear();
    frontier_.push_back(root);
    bfs_from(frontier_, 0);
  }
  for (BlendNodeId x : g.nodes.ids())
    if (floating(x) && !visited[x.index()]) schedule_.push_back({x, false, false});
  rank_in_schedule_.assign(n, n);
  for (std::size_t k = 0; k < schedule_.size(); ++k) rank_in_schedule_[schedule_[k].node.index()] = k;
}

void BlendEvaluator::constrain(BlendNodeId n) {
  const AugmentedGraph& g = plan_.graph();
  constraints_.clear();
  for (BlendEdgeId e : plan_.edges_of(n)) {
    BlendNodeId f;
    if (hanging_[n.index()] && hang_edge(e, &f) && placed_[f.index()]) {
      const AugmentedEdge& edge = g.edges[e];
      const EdgeSide& side = g.nodes[f].role == NodeRole::Shrink ? edge.source : edge.target;
      const PartCoord own_at = hang_coord(e, n);
      const Vec3 there = point(f, hang_coord(e, f));
      constraints_.push_back({point(n, own_at), edge.b == n ? Vec3(there + side.delta) : Vec3(there - side.delta), own_at,
                              rank_in_schedule_[f.index()] < rank_in_schedule_[n.index()]});
      continue;
    }
    if (!active(e)) {
      // A cut-off part set holds on through an edge of the input whose state it is nearer to.
      const AugmentedEdge& edge = g.edges[e];
      const BlendNodeId other = edge.other(n);
      if (!hanging_[n.index()] || !present(other) || floating(other) || !placed_[other.index()] || hanging_[other.index()] == 2)
        continue;
      const NodeMode m = mode_[n.index()];
      const bool towards_target = m == NodeMode::After || (m == NodeMode::Blend && lt_[n.index()] >= 0.5);
      const bool use_target = towards_target ? edge.target.present : !edge.source.present;
      const EdgeSide& side = use_target ? edge.target : edge.source;
      const auto side_coord = [&](BlendNodeId x) {
        const bool on_a = edge.a == x;
        const NodeMode mx = mode_[x.index()];
        if ((!use_target && mx == NodeMode::Before) || (use_target && mx == NodeMode::After))
          return middle(on_a ? side.on_a : side.on_b);
        return from_common(x, on_a ? side.common_a : side.common_b);
      };
      const PartCoord own_at = side_coord(n);
      const Vec3 there = point(other, side_coord(other));
      constraints_.push_back({point(n, own_at), edge.b == n ? Vec3(there + side.delta) : Vec3(there - side.delta), own_at,
                              rank_in_schedule_[other.index()] < rank_in_schedule_[n.index()]});
      continue;
    }
    const AugmentedEdge& edge = g.edges[e];
    const BlendNodeId other = edge.other(n);
    if (!placed_[other.index()]) continue;
    const PartCoord own_at = coord(e, n);
    const Vec3 there = point(other, coord(e, other));
    const Vec3 d = delta(e);
    constraints_.push_back({point(n, own_at), edge.b == n ? Vec3(there + d) : Vec3(there - d), own_at,
                            rank_in_schedule_[other.index()] < rank_in_schedule_[n.index()]});
  }
  int c = -1;
  if (crossing_owner_sliding(n, &c)) {
    // The contact slides along the structure path from its source neighbour to its target one.
    const CrossingContact& cc = plan_.crossings()[static_cast<std::size_t>(c)];
    const AugmentedEdge& es = g.edges[cc.source_edge];
    const AugmentedEdge& et = g.edges[cc.target_edge];
    const double lt = lt_[n.index()];
    const PartCoord own_at =
        lerp(es.a == n ? es.source.common_a : es.source.common_b, et.a == n ? et.target.common_a : et.target.common_b, lt);
    const Vec3 ds = es.b == n ? es.source.delta : Vec3(-es.source.delta);
    const Vec3 dt = et.b == n ? et.target.delta : Vec3(-et.target.delta);
    const Vec3 there = path_point(plan_.crossing_paths()[static_cast<std::size_t>(c)], lt, nullptr);
    constraints_.push_back({point(n, own_at), there + (1.0 - lt) * ds + lt * dt, own_at});
  }
  if (constraints_.empty()) return;
  fit_constraints(n);
  // A part whose fit leaves it touching none of the parts placed before it (inconsistent contacts)
  // is moved onto the one it misses least, so the structure stays connected (a tree of touches).
  bool any_earlier = false;
  for (const Constraint& k : constraints_) any_earlier = any_earlier || k.earlier;
  double best = std::numeric_limits<double>::infinity();
  Vec3 shift = Vec3::Zero();
  for (const Constraint& k : constraints_) {
    if (any_earlier && !k.earlier) continue;
    const Vec3 miss = k.wanted - point(n, k.at);
    if (miss.squaredNorm() < best) {
      best = miss.squaredNorm();
      shift = miss;
    }
  }
  if (std::sqrt(best) > kTouch * plan_.scale()) translate(n, shift);
}

void BlendEvaluator::fit_constraints(BlendNodeId n) {
  const BlendPlanOptions& o = plan_.options();
  if (constraints_.size() == 2) {
    const Constraint& a = constraints_[0];
    const Constraint& b = constraints_[1];
    const bool curve = geometry_[n.index()].count_v == 1;
    const double gap = curve ? std::abs(a.at.u - b.at.u) : std::hypot(a.at.u - b.at.u, a.at.v - b.at.v);
    if (gap >= o.relink_min_parameter_gap) {
      const double size = diagonal(geometry_[n.index()].controls);
      const double max_scale =
          size > 1e-12 ? std::min(o.relink_max_scale, 1.25 * plan_.max_extent(n) / size) : o.relink_max_scale;
      const double min_scale = std::min(o.relink_min_scale, max_scale);
      if (const auto map = similarity(a.now, b.now, a.wanted, b.wanted, min_scale, max_scale)) {
        apply(n, *map);
        return;
      }
      // Out of the scale range: the same fit with the scale clamped, centred between the handles
      // (both contacts off by the same amount instead of a pure translation).
      const Vec3 v = b.now - a.now, w = b.wanted - a.wanted;
      if (v.norm() > 1e-9 && w.norm() > 1e-9) {
        const double scale = std::clamp(w.norm() / v.norm(), min_scale, max_scale);
        Affine3 map = Affine3::Identity();
        map.linear() = scale * minimal_rotation(v.normalized(), w.normalized());
        map.translation() = 0.5 * (a.wanted + b.wanted) - map.linear() * (0.5 * (a.now + b.now));
        apply(n, map);
        return;
      }
    }
  }
  if (constraints_.size() >= 3) {
    // Three or more contacts: the least-squares similarity of all of them (Umeyama 1991). Its
    // translation takes the centroid of the part's contact points onto the centroid of where they
    // belong (the thesis' "translate the part's center towards the centroid of the contact points"),
    // and its rotation and scale (bounded as for two handles) close what a translation cannot.
    Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(constraints_.size())),
        to(3, static_cast<Eigen::Index>(constraints_.size()));
    for (std::size_t k = 0; k < constraints_.size(); ++k) {
      from.col(static_cast<Eigen::Index>(k)) = constraints_[k].now;
      to.col(static_cast<Eigen::Index>(k)) = constraints_[k].wanted;
    }
    const Eigen::Matrix4d m = Eigen::umeyama(from, to, true);
    const double scale = std::cbrt(std::abs(m.topLeftCorner<3, 3>().determinant()));
    const double size = diagonal(geometry_[n.index()].controls);
    const double max_scale = size > 1e-12 ? std::min(o.relink_max_scale, 1.25 * plan_.max_extent(n) / size) : o.relink_max_scale;
    if (m.allFinite() && scale >= std::min(o.relink_min_scale, max_scale) && scale <= max_scale) {
      Affine3 map = Affine3::Identity();
      map.linear() = m.topLeftCorner<3, 3>();
      map.translation() = m.topRightCorner<3, 1>();
      apply(n, map);
      return;
    }
  }
  Vec3 mean = Vec3::Zero();
  for (const Constraint& k : constraints_) mean += k.wanted - k.now;
  translate(n, mean / static_cast<double>(constraints_.size()));
}

void BlendEvaluator::place_null(BlendNodeId n) {
  const AugmentedNode& node = plan_.graph().nodes[n];
  const NullSeed* seed = plan_.seed_of(n);
  const double lt = ghost_[n.index()] ? 1.0 : lt_[n.index()];
  const double growth = node.role == NodeRole::Grow ? lt : 1.0 - lt;
  if (seed->kind == SeedKind::OnePoint) {
    if (!present(seed->seed)) return;  // the seed part is gone (a dependency the plan had to drop)
    const PartCoord at = from_common(seed->seed, lerp(seed->seed_at, seed->contact_at, growth));
    const Vec3 attach = point(seed->seed, at) + growth * seed->delta;
    translate(n, attach - point(n, seed->self_at));
    return;
  }
  if (seed->kind == SeedKind::TwoHandles) {
    const Vec3 wa = path_point(seed->path, 0.5 * (1.0 - growth), nullptr) + growth * seed->delta_a;
    const Vec3 wb = path_point(seed->path, 0.5 * (1.0 + growth), nullptr) + growth * seed->delta_b;
    const Vec3 pa = point(n, seed->self_a), pb = point(n, seed->self_b);
    if (const auto map = similarity(pa, pb, wa, wb, 0.0, std::numeric_limits<double>::infinity())) {
      apply(n, *map);
    } else {
      // Handles (nearly) together: the part is a point at the central joint.
      NodeGeometry& g = geometry_[n.index()];
      const Vec3 mid = 0.5 * (wa + wb);
      for (Vec3& x : g.controls) x = mid;
      Affine3 collapse = Affine3::Identity();
      collapse.linear().setZero();
      collapse.translation() = mid;
      g.placement = collapse;
    }
  }
}

void BlendEvaluator::relink() {
  if (schedule_key_ != phase_key_) {
    rebuild_schedule();
    schedule_key_ = phase_key_;
  }
  std::fill(placed_.begin(), placed_.end(), 0);
  for (const Step& s : schedule_) {
    if (!s.fixed) {
      if (floating(s.node))
        place_null(s.node);
      else
        constrain(s.node);
    }
    placed_[s.node.index()] = 1;
  }
  // Further sweeps in the same order, each part now fitted to all its neighbours (also those placed
  // after it): contacts closing a cycle of the structure (two posts and a rail on a seat) are
  // relaxed instead of left to the last part placed.
  for (std::size_t sweep = 1; sweep < plan_.options().relink_sweeps; ++sweep)
    for (const Step& s : schedule_) {
      if (s.fixed) continue;
      if (floating(s.node))
        place_null(s.node);
      else
        constrain(s.node);
    }
}

void BlendEvaluator::anchor_floor() {
  double lowest = std::numeric_limits<double>::infinity();
  for (BlendNodeId id : plan_.graph().nodes.ids()) {
    if (!present(id)) continue;
    for (const Vec3& x : geometry_[id.index()].controls) lowest = std::min(lowest, x.z());
  }
  if (!std::isfinite(lowest)) return;
  const double floor = (1.0 - t_) * plan_.source_floor() + t_ * plan_.target_floor();
  const Vec3 d(0.0, 0.0, floor - lowest);
  if (std::abs(d.z()) < kTiny) return;
  for (BlendNodeId id : plan_.graph().nodes.ids())
    if (present(id)) translate(id, d);
}

void BlendEvaluator::evaluate(double t) {
  set_times(t);
  for (BlendNodeId id : plan_.graph().nodes.ids())
    if (present(id) || ghost_[id.index()]) intrinsic(id);
  relink();
  if (anchor_ == BlendAnchor::Floor) anchor_floor();
}

void BlendEvaluator::load(const InBetween& ib) {
  const AugmentedGraph& g = plan_.graph();
  if (ib.local_t.size() != g.nodes.size() || ib.nodes.size() != ib.graph.part_count())
    throw InvalidInput("in-between of '" + ib.graph.name + "' does not fit the plan: " + std::to_string(ib.local_t.size()) +
                       " local times for " + std::to_string(g.nodes.size()) + " nodes, " + std::to_string(ib.nodes.size()) +
                       " node ids for " + std::to_string(ib.graph.part_count()) + " parts");
  t_ = ib.t;
  std::fill(mode_.begin(), mode_.end(), NodeMode::Absent);
  for (BlendNodeId id : g.nodes.ids()) lt_[id.index()] = ib.local_t[id];
  for (std::size_t i = 0; i < ib.nodes.size(); ++i) {
    const BlendNodeId id = ib.nodes[i];
    if (!g.nodes.contains(id))
      throw InvalidInput("in-between part " + std::to_string(i) + " names node " + std::to_string(id.value));
    const double lt = lt_[id.index()];
    mode_[id.index()] = lt <= 0.0 && g.nodes[id].before  ? NodeMode::Before
                        : lt >= 1.0 && g.nodes[id].after ? NodeMode::After
                                                         : NodeMode::Blend;
    NodeGeometry& geo = geometry_[id.index()];
    load_geometry(ib.graph.parts[PartId(i)].geometry, geo.controls, geo.count_u, geo.count_v);
  }
}

// The sparse queries are every (R−1)/(Q−1)-th dense reference: j/(Q−1) and j·k/(R−1) are the same
// rational, so the same double, the same basis and the same point.
static_assert((kFilterReferenceCurve - 1) % (kFilterQueryCurve - 1) == 0);
static_assert((kFilterReferenceSheet - 1) % (kFilterQuerySheet - 1) == 0);

void BlendEvaluator::sample(BlendNodeId n) {
  const NodeGeometry& g = geometry_[n.index()];
  const bool curve = g.count_v == 1;
  const std::size_t e = curve ? kFilterReferenceCurve : kFilterReferenceSheet;
  const auto table = [&](std::size_t count, std::vector<BasisAtParameter>& local) -> const std::vector<BasisAtParameter>& {
    if (const auto* t = plan_.basis_table(count, e)) return *t;
    local.resize(e);
    for (std::size_t j = 0; j < e; ++j) local[j] = clamped_basis(count, static_cast<double>(j) / static_cast<double>(e - 1));
    return local;
  };
  const std::size_t r0 = references_.size(), q0 = queries_.size();
  reference_begin_[n.index()] = r0;
  query_begin_[n.index()] = q0;
  const auto& bu = table(g.count_u, local_u_);
  if (curve) {
    for (std::size_t j = 0; j < e; ++j) {
      Vec3 p = Vec3::Zero();
      for (std::size_t k = 0; k < bu[j].count; ++k) p += bu[j].weight[k] * g.controls[bu[j].first + k];
      references_.push_back(p);
    }
    constexpr std::size_t stride = (kFilterReferenceCurve - 1) / (kFilterQueryCurve - 1);
    for (std::size_t j = 0; j < kFilterQueryCurve; ++j) queries_.push_back(references_[r0 + stride * j]);
  } else {
    const auto& bv = table(g.count_v, local_v_);
    for (std::size_t i = 0; i < e; ++i)
      for (std::size_t j = 0; j < e; ++j) {
        Vec3 p = Vec3::Zero();
        for (std::size_t a = 0; a < bu[i].count; ++a) {
          Vec3 row = Vec3::Zero();
          const std::size_t base = (bu[i].first + a) * g.count_v + bv[j].first;
          for (std::size_t b = 0; b < bv[j].count; ++b) row += bv[j].weight[b] * g.controls[base + b];
          p += bu[i].weight[a] * row;
        }
        references_.push_back(p);
      }
    constexpr std::size_t stride = (kFilterReferenceSheet - 1) / (kFilterQuerySheet - 1);
    for (std::size_t i = 0; i < kFilterQuerySheet; ++i)
      for (std::size_t j = 0; j < kFilterQuerySheet; ++j) queries_.push_back(references_[r0 + (stride * i) * e + stride * j]);
  }
  reference_count_[n.index()] = references_.size() - r0;
  query_count_[n.index()] = queries_.size() - q0;
}

PlausibilityScores BlendEvaluator::score() {
  const AugmentedGraph& g = plan_.graph();
  const double ell = plan_.scale();
  const PlausibilityThresholds& th = plan_.options().thresholds;
  PlausibilityScores s;
  queries_.clear();
  references_.clear();
  std::fill(reference_count_.begin(), reference_count_.end(), kUnsampled);
  // Every present node when the global check runs (in node order: the centre below sums them in
  // it); otherwise only the members of groups that are checked, when first needed. The buffers are
  // reserved for every node at once, so the spans handed out stay valid.
  const GlobalSymmetryReference& global = plan_.global_symmetry();
  if (global.both_symmetric)
    for (BlendNodeId id : g.nodes.ids())
      if (present(id)) sample(id);
  const auto ensure = [&](BlendNodeId id) {
    if (reference_count_[id.index()] == kUnsampled) sample(id);
  };
  const auto queries_of = [&](BlendNodeId id) {
    ensure(id);
    return std::span<const Vec3>(queries_.data() + query_begin_[id.index()], query_count_[id.index()]);
  };
  const auto references_of = [&](BlendNodeId id) {
    ensure(id);
    return std::span<const Vec3>(references_.data() + reference_begin_[id.index()], reference_count_[id.index()]);
  };

  if (global.both_symmetric && !queries_.empty()) {
    Vec3 centre = Vec3::Zero();
    for (const Vec3& r : references_) centre += r;
    centre /= static_cast<double>(references_.size());
    sorted_references_.assign(references_);
    const double d = std::min(mirror_deviation(queries_, sorted_references_, global.source.normal, centre),
                              mirror_deviation(queries_, sorted_references_, global.target.normal, centre));
    s.global_checked = true;
    s.global_symmetry = d / ell;
    s.global_rejected = s.global_symmetry > th.global_symmetry;
  }

  std::vector<std::span<const Vec3>> member_queries, member_references;
  for (const GroupCheck& check : plan_.group_checks()) {
    bool all_present = true, pure = true, same_time = true;
    const double t0 = lt_[check.members.front().index()];
    for (BlendNodeId m : check.members) {
      if (!present(m)) {
        all_present = false;
        break;
      }
      const NodeMode mode = mode_[m.index()];
      pure = pure && mode == (check.from_source ? NodeMode::Before : NodeMode::After);
      same_time = same_time && std::abs(lt_[m.index()] - t0) < 1e-12;
    }
    if (!all_present || !(pure || (check.persists && same_time))) continue;
    double d = 0.0;
    if (check.kind == SymmetryKind::Reflection) {
      d = reflection_deviation(queries_of(check.members[0]), references_of(check.members[0]), queries_of(check.members[1]),
                               references_of(check.members[1]));
    } else {
      member_queries.clear();
      member_references.clear();
      for (BlendNodeId m : check.members) {
        member_queries.push_back(queries_of(m));
        member_references.push_back(references_of(m));
      }
      d = rotation_deviation(member_queries, member_references);
    }
    ++s.groups_checked;
    s.group_symmetry = std::max(s.group_symmetry, d / ell);
  }
  s.group_rejected = s.group_symmetry > th.group_symmetry;

  for (BlendEdgeId e : g.edges.ids()) {
    const AugmentedEdge& edge = g.edges[e];
    if (!edge.in_both_inputs() || !active(e)) continue;
    const Vec3 gap = point(edge.b, coord(e, edge.b)) - point(edge.a, coord(e, edge.a)) - delta(e);
    ++s.contacts_checked;
    s.contact = std::max(s.contact, gap.norm() / ell);
  }
  s.contact_rejected = s.contact > th.contact;
  return s;
}

InBetween BlendEvaluator::emit(const PlausibilityScores& scores) const {
  const AugmentedGraph& g = plan_.graph();
  InBetween out;
  out.t = t_;
  out.scores = scores;
  out.local_t.resize(g.nodes.size());
  for (BlendNodeId id : g.nodes.ids()) out.local_t[id] = lt_[id.index()];
  StructureGraph& graph = out.graph;
  graph.name = plan_.source().name + " ~ " + plan_.target().name;
  std::vector<PartId> part_of(g.nodes.size());
  for (BlendNodeId id : g.nodes.ids()) {
    if (!present(id)) continue;
    const NodeGeometry& geo = geometry_[id.index()];
    Part part;
    part.name = g.nodes[id].name;
    if (geo.count_v == 1)
      part.geometry = BSplineCurve(geo.controls);
    else
      part.geometry = BSplineSheet(geo.count_u, geo.count_v, geo.controls);
    part_of[id.index()] = graph.parts.push_back(std::move(part));
    out.nodes.push_back(id);
    const NodeMode m = mode_[id.index()];
    out.phases.push_back(m == NodeMode::Before ? PartPhase::Source
                                               : (m == NodeMode::After ? PartPhase::Target : PartPhase::Blending));
    out.placement.push_back(geo.placement);
  }
  const auto add_contact = [&](BlendNodeId a, BlendNodeId b, std::vector<PartCoord> ca, std::vector<PartCoord> cb,
                               ContactKind kind) {
    Contact c;
    c.name = g.nodes[a].name + " : " + g.nodes[b].name;
    c.a = part_of[a.index()];
    c.b = part_of[b.index()];
    assert(c.a.is_valid() && c.b.is_valid() && "a contact joins two present nodes");
    c.kind = kind;
    for (PartCoord& x : ca) x = clamp_coord(x);
    for (PartCoord& x : cb) x = clamp_coord(x);
    c.coords_a = std::move(ca);
    c.coords_b = std::move(cb);
    graph.contacts.push_back(std::move(c));
  };
  for (BlendEdgeId e : g.edges.ids()) {
    if (!active(e)) continue;
    const AugmentedEdge& edge = g.edges[e];
    const NodeMode ma = mode_[edge.a.index()], mb = mode_[edge.b.index()];
    // Both ends in the pure state of one side: that side's full coordinate lists and kind.
    const EdgeSide* whole = nullptr;
    if (ma == NodeMode::Before && mb == NodeMode::Before && edge.source.present) whole = &edge.source;
    if (ma == NodeMode::After && mb == NodeMode::After && edge.target.present) whole = &edge.target;
    if (whole && whole->on_a.size() == whole->on_b.size()) {
      add_contact(edge.a, edge.b, whole->on_a, whole->on_b, whole->kind);
    } else {
      add_contact(edge.a, edge.b, {coord(e, edge.a)}, {coord(e, edge.b)}, ContactKind::Point);
    }
  }
  // Parts hanging from a growing / shrinking part touch it.
  for (BlendEdgeId e : g.edges.ids()) {
    BlendNodeId f;
    if (!hang_edge(e, &f)) continue;
    const AugmentedEdge& edge = g.edges[e];
    const BlendNodeId s = edge.other(f);
    if (!hanging_[s.index()]) continue;
    if (present(f)) {
      add_contact(edge.a, edge.b, {hang_coord(e, edge.a)}, {hang_coord(e, edge.b)}, ContactKind::Point);
    } else if (const NullSeed* seed = plan_.seed_of(f);
               seed->kind == SeedKind::OnePoint && present(seed->seed) && seed->seed != s) {
      add_contact(s, seed->seed, {hang_coord(e, s)}, {from_common(seed->seed, seed->seed_at)},
                  ContactKind::Point);  // where f collapsed
    }
  }
  // Contacts of sliding crossings and of growing / shrinking parts with their seeds.
  for (std::size_t k = 0; k < plan_.crossings().size(); ++k) {
    const CrossingContact& cc = plan_.crossings()[k];
    if (!crossing_owner_sliding(cc.owner, nullptr)) continue;
    const AugmentedEdge& es = g.edges[cc.source_edge];
    const AugmentedEdge& et = g.edges[cc.target_edge];
    const double lt = lt_[cc.owner.index()];
    const PartCoord own_at = lerp(es.a == cc.owner ? es.source.common_a : es.source.common_b,
                                  et.a == cc.owner ? et.target.common_a : et.target.common_b, lt);
    NodePoint nearest;
    (void)path_point(plan_.crossing_paths()[k], lt, &nearest);
    if (nearest.node != cc.owner && present(nearest.node))
      add_contact(cc.owner, nearest.node, {own_at}, {from_common(nearest.node, nearest.at)}, ContactKind::Point);
  }
  for (BlendNodeId id : g.nodes.ids()) {
    if (!floating(id) || !present(id)) continue;
    const NullSeed* seed = plan_.seed_of(id);
    const double lt = lt_[id.index()];
    const double growth = g.nodes[id].role == NodeRole::Grow ? lt : 1.0 - lt;
    if (seed->kind == SeedKind::OnePoint && present(seed->seed)) {
      add_contact(id, seed->seed, {seed->self_at}, {from_common(seed->seed, lerp(seed->seed_at, seed->contact_at, growth))},
                  ContactKind::Point);
    } else if (seed->kind == SeedKind::TwoHandles) {
      NodePoint na, nb;
      (void)path_point(seed->path, 0.5 * (1.0 - growth), &na);
      (void)path_point(seed->path, 0.5 * (1.0 + growth), &nb);
      if (present(na.node)) add_contact(id, na.node, {seed->self_a}, {from_common(na.node, na.at)}, ContactKind::Point);
      if (present(nb.node)) add_contact(id, nb.node, {seed->self_b}, {from_common(nb.node, nb.at)}, ContactKind::Point);
    }
  }
  // Groups of each input whose members are all present, each on that input's side of its op.
  const auto on_source_side = [&](BlendNodeId id) {
    const NodeMode m = mode_[id.index()];
    return m == NodeMode::Before || (m == NodeMode::Blend && lt_[id.index()] < 0.5);
  };
  const auto on_target_side = [&](BlendNodeId id) {
    const NodeMode m = mode_[id.index()];
    return m == NodeMode::After || (m == NodeMode::Blend && lt_[id.index()] >= 0.5);
  };
  for (int side = 0; side < 2; ++side) {
    const bool from_source = side == 0;
    const StructureGraph& input = from_source ? plan_.source() : plan_.target();
    for (const SymmetryGroup& group : input.groups) {
      std::vector<PartId> members;
      for (PartId p : group.members) {
        BlendNodeId holder;
        if (from_source) {
          holder = g.node_of_source_part[p];
          if (!present(holder)) holder = BlendNodeId();
        } else {
          for (BlendNodeId c : g.nodes_of_target_part[p]) {
            if (!present(c)) continue;
            if (holder.is_valid()) {  // several present holders (mid-merge): no single member
              holder = BlendNodeId();
              break;
            }
            holder = c;
          }
        }
        if (!holder.is_valid() || !(from_source ? on_source_side(holder) : on_target_side(holder))) {
          members.clear();
          break;
        }
        members.push_back(part_of[holder.index()]);
      }
      if (members.size() >= 2) graph.groups.push_back(detect_symmetry(graph, std::move(members)));
    }
  }
  return out;
}

}  // namespace topomorph::detail
