// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: seed regions of null nodes (thesis §4.4.3).
#include "core/blend/seed_region.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "core/blend/geometry_util.h"

namespace topomorph {
namespace {

// A contact of the null node on its own side.
struct Candidate {
  BlendNodeId other;
  PartCoord self_at;   // on the null part (input coordinates)
  PartCoord other_at;  // on the other node (common coordinates)
  Vec3 delta;          // null point − other point
  int availability = 0;
  std::optional<GroupId> group;  // of the other node's input part on this side
};

const PartGeometry& side_geometry(const AugmentedNode& n, bool source_side) {
  if (n.pair && is_blended_role(n.role)) return source_side ? n.pair->source : n.pair->target;
  return source_side ? *n.before : *n.after;
}

bool acceptable(NodeRole r, bool grow) {
  if (grow) return r == NodeRole::Morph || r == NodeRole::SplitPiece || r == NodeRole::MergeTarget || r == NodeRole::Grow;
  return r == NodeRole::Morph || r == NodeRole::SplitSource || r == NodeRole::MergePiece || r == NodeRole::Shrink;
}

int availability(NodeRole r) {
  if (r == NodeRole::Morph) return 0;
  if (r == NodeRole::Grow || r == NodeRole::Shrink) return 2;
  return 1;
}

// Prominence of a symmetry group (Wang et al.'s precedence: rotation before reflection, higher order
// first); lower is more prominent.
std::pair<int, int> prominence(const SymmetryGroup& g) {
  switch (g.kind) {
    case SymmetryKind::Rotation:
      return {0, -static_cast<int>(g.members.size())};
    case SymmetryKind::Reflection:
      return {1, 0};
    case SymmetryKind::Translation:
      return {2, -static_cast<int>(g.members.size())};
    case SymmetryKind::Unknown:
      break;
  }
  return {3, 0};
}

// The point of `g` closest to the ray o + λ d (λ ≥ 0): dense samples, then a few alternating steps.
PartCoord closest_to_ray(const PartGeometry& g, const Vec3& o, const Vec3& d) {
  const std::size_t e = detail::is_curve(g) ? 33 : 9;
  const std::vector<Vec3> s = detail::sample(g, e);
  const auto ray_distance = [&](const Vec3& q) {
    const double lambda = std::max(0.0, (q - o).dot(d));
    return (q - (o + lambda * d)).squaredNorm();
  };
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double dist = ray_distance(s[i]);
    if (dist < best_d) {
      best_d = dist;
      best = i;
    }
  }
  PartCoord c = detail::is_curve(g) ? PartCoord{static_cast<double>(best) / static_cast<double>(e - 1), 0.0}
                                    : PartCoord{static_cast<double>(best / e) / static_cast<double>(e - 1),
                                                static_cast<double>(best % e) / static_cast<double>(e - 1)};
  for (int iter = 0; iter < 3; ++iter) {
    const Vec3 q = detail::point_at(g, c);
    const double lambda = std::max(0.0, (q - o).dot(d));
    c = detail::project(g, o + lambda * d);
  }
  return c;
}

// The outward tangent of a part at a boundary coordinate; nullopt inside the part.
std::optional<Vec3> outward_tangent(const PartGeometry& g, PartCoord c) {
  constexpr double kBoundary = 0.15;
  if (detail::is_curve(g)) {
    if (c.u > kBoundary && c.u < 1.0 - kBoundary) return std::nullopt;
    const Vec3 d = std::get<BSplineCurve>(g).derivative(c.u);
    if (d.norm() < 1e-12) return std::nullopt;
    return Vec3((c.u < 0.5 ? -d : d).normalized());
  }
  const bool edge = c.u <= kBoundary || c.u >= 1.0 - kBoundary || c.v <= kBoundary || c.v >= 1.0 - kBoundary;
  if (!edge) return std::nullopt;
  const BSplineSheet& s = std::get<BSplineSheet>(g);
  Vec3 d = s.point(c.u, c.v) - s.point(0.5, 0.5);
  const Vec3 n = s.frame(c.u, c.v).normal;
  d -= d.dot(n) * n;
  if (d.norm() < 1e-12) return std::nullopt;
  return Vec3(d.normalized());
}

Vec3 path_middle(const AugmentedGraph& graph, const StructurePath& path, bool source_side) {
  const auto [i, w] = path.locate(0.5);
  const auto at = [&](std::size_t k) {
    const NodePoint& p = path.points[k];
    return detail::point_at(side_geometry(graph.nodes[p.node], source_side), p.at);
  };
  return (1.0 - w) * at(i) + w * at(std::min(i + 1, path.points.size() - 1));
}

}  // namespace

std::vector<NullSeed> find_null_seeds(const AugmentedGraph& graph, const StructureGraph& source, const StructureGraph& target) {
  std::vector<std::size_t> degree(graph.nodes.size(), 0);
  for (const AugmentedEdge& e : graph.edges) {
    ++degree[e.a.index()];
    ++degree[e.b.index()];
  }
  std::vector<bool> morph_nodes(graph.nodes.size(), false);
  for (BlendNodeId n : graph.nodes.ids()) morph_nodes[n.index()] = graph.nodes[n].role == NodeRole::Morph;

  // Every null node's contacts on its own side.
  const auto candidates_of = [&](BlendNodeId n) {
    const AugmentedNode& node = graph.nodes[n];
    const bool grow = node.role == NodeRole::Grow;
    const bool source_side = !grow;
    const StructureGraph& input = source_side ? source : target;
    std::vector<Candidate> out;
    for (BlendEdgeId eid : graph.edges_of(n)) {
      const AugmentedEdge& e = graph.edges[eid];
      const EdgeSide& side = source_side ? e.source : e.target;
      if (!side.present) continue;
      const BlendNodeId m = e.other(n);
      const AugmentedNode& other = graph.nodes[m];
      if (!acceptable(other.role, grow)) continue;
      Candidate c;
      c.other = m;
      const bool on_a = e.a == n;
      c.self_at = on_a ? side.common_a : side.common_b;
      c.other_at = on_a ? side.common_b : side.common_a;
      c.delta = on_a ? Vec3(-side.delta) : side.delta;
      c.availability = availability(other.role);
      const PartId other_part = source_side ? other.source_part : other.target_part;
      if (other_part.is_valid()) c.group = input.group_of(other_part);
      out.push_back(c);
    }
    return out;
  };
  // Seeds form a forest towards the structure: null nodes touching a non-null node (anchors) seed on
  // it; the others on a null neighbour one step nearer an anchor; a set of null nodes touching no
  // other node (a sub-assembly missing on one side) grows from its most connected member, in place.
  const std::size_t count = graph.nodes.size();
  std::vector<std::vector<Candidate>> cands(count);
  constexpr std::size_t kUnreached = static_cast<std::size_t>(-1);
  std::vector<std::size_t> depth(count, kUnreached);
  std::vector<bool> free_root(count, false);
  std::vector<BlendNodeId> queue;
  for (BlendNodeId n : graph.nodes.ids()) {
    const NodeRole r = graph.nodes[n].role;
    if (r != NodeRole::Grow && r != NodeRole::Shrink) continue;
    cands[n.index()] = candidates_of(n);
    for (const Candidate& c : cands[n.index()])
      if (c.availability < 2 && depth[n.index()] == kUnreached) {
        depth[n.index()] = 0;
        queue.push_back(n);
      }
  }
  const auto spread = [&]() {
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const BlendNodeId x = queue[head];
      for (BlendNodeId y : graph.nodes.ids()) {
        if (depth[y.index()] != kUnreached || cands[y.index()].empty()) continue;
        for (const Candidate& c : cands[y.index()])
          if (c.other == x) {
            depth[y.index()] = depth[x.index()] + 1;
            queue.push_back(y);
            break;
          }
      }
    }
  };
  spread();
  for (BlendNodeId n : graph.nodes.ids()) {
    const NodeRole r = graph.nodes[n].role;
    if ((r != NodeRole::Grow && r != NodeRole::Shrink) || depth[n.index()] != kUnreached) continue;
    // An unanchored set: its member with the most contacts (then the lowest id) is the free root.
    std::vector<BlendNodeId> members{n};
    std::vector<bool> seen(count, false);
    seen[n.index()] = true;
    for (std::size_t head = 0; head < members.size(); ++head)
      for (const Candidate& c : cands[members[head].index()])
        if (!seen[c.other.index()]) {
          seen[c.other.index()] = true;
          members.push_back(c.other);
        }
    BlendNodeId root = n;
    for (BlendNodeId m : members)
      if (cands[m.index()].size() > cands[root.index()].size() ||
          (cands[m.index()].size() == cands[root.index()].size() && m < root))
        root = m;
    free_root[root.index()] = true;
    depth[root.index()] = 0;
    queue.assign(1, root);
    spread();
  }

  std::vector<NullSeed> seeds;
  // Symmetric choice: the seed node chosen by the first member of each (side, group).
  std::map<std::pair<bool, GroupId>, BlendNodeId> first_choice;
  for (BlendNodeId n : graph.nodes.ids()) {
    const AugmentedNode& node = graph.nodes[n];
    if (node.role != NodeRole::Grow && node.role != NodeRole::Shrink) continue;
    const bool grow = node.role == NodeRole::Grow;
    const bool source_side = !grow;
    const StructureGraph& input = source_side ? source : target;
    const PartId own_part = source_side ? node.source_part : node.target_part;
    const PartGeometry& own = source_side ? *node.before : *node.after;
    const Vec3 own_centre = detail::control_centroid(detail::controls_of(own));
    const double own_diagonal = detail::diagonal(detail::controls_of(own));

    std::vector<Candidate> candidates;
    if (!free_root[n.index()])
      for (const Candidate& c : cands[n.index()]) {
        const bool towards = depth[n.index()] == 0 ? c.availability < 2 : depth[c.other.index()] + 1 == depth[n.index()];
        if (towards) candidates.push_back(c);
      }

    NullSeed seed;
    seed.node = n;
    seed.seed_position = own_centre;
    if (candidates.empty()) {
      seeds.push_back(seed);
      continue;
    }
    const std::optional<GroupId> own_group = input.group_of(own_part);

    // Most prominent symmetry group with at least two members among the neighbours.
    std::map<GroupId, std::vector<std::size_t>> by_group;
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (candidates[i].group) by_group[*candidates[i].group].push_back(i);
    std::optional<GroupId> prominent;
    std::tuple<int, int, double> best_rank{std::numeric_limits<int>::max(), 0, 0.0};
    for (const auto& [gid, members] : by_group) {
      std::vector<BlendNodeId> distinct;
      Vec3 centroid = Vec3::Zero();
      for (std::size_t i : members) {
        if (std::find(distinct.begin(), distinct.end(), candidates[i].other) != distinct.end()) continue;
        distinct.push_back(candidates[i].other);
        centroid += detail::control_centroid(detail::controls_of(side_geometry(graph.nodes[candidates[i].other], source_side)));
      }
      if (distinct.size() < 2) continue;
      centroid /= static_cast<double>(distinct.size());
      const auto [kind_rank, order_rank] = prominence(input.groups[gid]);
      if (kind_rank > 1) continue;  // the thesis ranks reflection and rotation groups
      const std::tuple<int, int, double> rank{kind_rank, order_rank, (centroid - own_centre).norm()};
      if (rank < best_rank) {
        best_rank = rank;
        prominent = gid;
      }
    }

    if (prominent) {
      // Two handles on the members whose contacts lie farthest apart on the null part.
      const auto& members = by_group[*prominent];
      double far = -1.0;
      std::size_t bi = 0, bj = 0;
      for (std::size_t x = 0; x < members.size(); ++x)
        for (std::size_t y = x + 1; y < members.size(); ++y) {
          const Candidate& a = candidates[members[x]];
          const Candidate& b = candidates[members[y]];
          if (a.other == b.other) continue;
          const double d = (detail::point_at(own, a.self_at) - detail::point_at(own, b.self_at)).norm();
          if (d > far) {
            far = d;
            bi = members[x];
            bj = members[y];
          }
        }
      const Candidate& a = candidates[bi];
      const Candidate& b = candidates[bj];
      const double param_gap = std::hypot(a.self_at.u - b.self_at.u, a.self_at.v - b.self_at.v);
      if (far > 0.1 * own_diagonal && param_gap >= 0.25 && a.availability == 0 && b.availability == 0) {
        if (auto path = find_structure_path(graph, source_side, {a.other, a.other_at}, {b.other, b.other_at}, morph_nodes)) {
          seed.kind = SeedKind::TwoHandles;
          seed.path = std::move(*path);
          seed.self_a = a.self_at;
          seed.self_b = b.self_at;
          seed.delta_a = a.delta;
          seed.delta_b = b.delta;
          seed.seed_position = path_middle(graph, seed.path, source_side);
          seeds.push_back(std::move(seed));
          continue;
        }
      }
    }

    // One seed part: symmetric preference, then Morph nodes, valence, proximity, id.
    std::optional<BlendNodeId> preferred;
    std::optional<GroupId> preferred_group;
    if (own_group) {
      if (const auto it = first_choice.find({source_side, *own_group}); it != first_choice.end()) {
        preferred = it->second;
        const AugmentedNode& p = graph.nodes[*preferred];
        const PartId pp = source_side ? p.source_part : p.target_part;
        if (pp.is_valid()) preferred_group = input.group_of(pp);
      }
    }
    // Reach: how much of the structure lies beyond each neighbour once the part (and the unmatched
    // members of its symmetry group, which move with it) is gone. Seeding on the larger side lets the
    // rest keep hanging together while the part grows or shrinks (a seat tube shrinks into the frame,
    // not into the saddle post).
    std::vector<bool> removed(input.part_count(), false);
    removed[own_part.index()] = true;
    if (own_group)
      for (PartId m : input.groups[*own_group].members) {
        const BlendNodeId holder = source_side ? graph.node_of_source_part[m] : graph.nodes_of_target_part[m].front();
        if (graph.nodes[holder].role == node.role) removed[m.index()] = true;
      }
    std::vector<std::size_t> root(input.part_count());
    for (std::size_t k = 0; k < root.size(); ++k) root[k] = k;
    const auto find = [&root](std::size_t x) {
      while (root[x] != x) x = root[x] = root[root[x]];
      return x;
    };
    for (const Contact& ct : input.contacts)
      if (!removed[ct.a.index()] && !removed[ct.b.index()]) root[find(ct.a.index())] = find(ct.b.index());
    std::vector<std::size_t> size(input.part_count(), 0);
    for (std::size_t k = 0; k < root.size(); ++k)
      if (!removed[k]) ++size[find(k)];
    const auto reach = [&](const Candidate& c) -> long {
      const AugmentedNode& other = graph.nodes[c.other];
      const PartId part = source_side ? other.source_part : other.target_part;
      if (!part.is_valid() || removed[part.index()]) return 0;
      return static_cast<long>(size[find(part.index())]);
    };
    const auto key = [&](const Candidate& c) {
      int symmetric = 2;
      if (preferred_group && c.group == preferred_group)
        symmetric = 0;
      else if (preferred && c.other == *preferred)
        symmetric = 1;
      const Vec3 centre = detail::control_centroid(detail::controls_of(side_geometry(graph.nodes[c.other], source_side)));
      return std::make_tuple(-reach(c), symmetric, c.availability, -static_cast<long>(degree[c.other.index()]),
                             (centre - own_centre).norm(), c.other.value);
    };
    std::size_t best = 0;
    for (std::size_t i = 1; i < candidates.size(); ++i)
      if (key(candidates[i]) < key(candidates[best])) best = i;
    if (prominent && !preferred) {
      // With a prominent group but no usable path, seed on its member nearest the part.
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t i : by_group[*prominent]) {
        const Vec3 centre =
            detail::control_centroid(detail::controls_of(side_geometry(graph.nodes[candidates[i].other], source_side)));
        const double d = (centre - own_centre).norm();
        if (d < nearest - 1e-12 || (std::abs(d - nearest) <= 1e-12 && candidates[i].other < candidates[best].other)) {
          nearest = d;
          best = i;
        }
      }
    }
    const Candidate& c = candidates[best];
    seed.kind = SeedKind::OnePoint;
    seed.seed = c.other;
    seed.self_at = c.self_at;
    seed.contact_at = c.other_at;
    seed.delta = c.delta;
    seed.seed_at = c.other_at;
    const PartGeometry& seed_geometry = side_geometry(graph.nodes[c.other], source_side);
    if (const auto tangent = outward_tangent(own, c.self_at)) {
      const PartCoord continued = closest_to_ray(seed_geometry, detail::point_at(own, c.self_at), *tangent);
      const double moved = (detail::point_at(seed_geometry, continued) - detail::point_at(seed_geometry, c.other_at)).norm();
      if (moved <= 0.5 * own_diagonal) seed.seed_at = continued;
    }
    const NodeRole r = graph.nodes[c.other].role;
    if (grow && (r == NodeRole::SplitPiece || r == NodeRole::MergeTarget || r == NodeRole::Grow))
      seed.dependency = SeedDependency::AfterSeedDone;
    if (!grow && (r == NodeRole::SplitSource || r == NodeRole::MergePiece || r == NodeRole::Shrink))
      seed.dependency = SeedDependency::BeforeSeedStarts;
    seed.seed_position = detail::point_at(seed_geometry, seed.seed_at) + seed.delta;
    if (own_group) first_choice.emplace(std::make_pair(source_side, *own_group), c.other);
    seeds.push_back(std::move(seed));
  }
  return seeds;
}

}  // namespace topomorph
