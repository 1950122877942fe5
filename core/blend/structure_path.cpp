// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: paths over the structure.
#include "core/blend/structure_path.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "core/blend/geometry_util.h"

namespace topomorph {
namespace {

struct Vertex {
  NodePoint point;
  Vec3 position;
};

struct Arc {
  std::size_t to;
  double length;
};

class PathGraph {
 public:
  std::size_t add(NodePoint p, const Vec3& x) {
    vertices_.push_back({p, x});
    arcs_.emplace_back();
    return vertices_.size() - 1;
  }
  void link(std::size_t a, std::size_t b) {
    const double d = (vertices_[a].position - vertices_[b].position).norm();
    arcs_[a].push_back({b, d});
    arcs_[b].push_back({a, d});
  }
  void link(std::size_t a, std::size_t b, double d) {
    arcs_[a].push_back({b, d});
    arcs_[b].push_back({a, d});
  }
  [[nodiscard]] const Vertex& vertex(std::size_t i) const { return vertices_[i]; }

  std::optional<std::vector<std::size_t>> shortest(std::size_t from, std::size_t to) const {
    std::vector<double> dist(vertices_.size(), std::numeric_limits<double>::infinity());
    std::vector<std::size_t> prev(vertices_.size(), SIZE_MAX);
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    dist[from] = 0.0;
    heap.push({0.0, from});
    while (!heap.empty()) {
      const auto [d, v] = heap.top();
      heap.pop();
      if (d > dist[v]) continue;
      if (v == to) break;
      for (const Arc& a : arcs_[v]) {
        const double nd = d + a.length;
        // Strict improvement only: zero-length arcs (touching contacts) must not re-parent settled
        // vertices. The heap orders (distance, index) pairs, so the result is deterministic.
        if (nd < dist[a.to]) {
          dist[a.to] = nd;
          prev[a.to] = v;
          heap.push({nd, a.to});
        }
      }
    }
    if (!std::isfinite(dist[to])) return std::nullopt;
    std::vector<std::size_t> out;
    for (std::size_t v = to; v != SIZE_MAX; v = prev[v]) out.push_back(v);
    std::reverse(out.begin(), out.end());
    return out;
  }

 private:
  std::vector<Vertex> vertices_;
  std::vector<std::vector<Arc>> arcs_;
};

const PartGeometry& geometry_of(const AugmentedNode& n, bool source_side) {
  return source_side ? n.pair->source : n.pair->target;
}

// Samples of one node in the path graph, and how to attach an extra point to them.
struct NodeSamples {
  bool curve = true;
  std::size_t e = 0;
  std::size_t first = 0;  // vertex index of sample 0
};

}  // namespace

std::pair<std::size_t, double> StructurePath::locate(double s) const {
  if (points.size() < 2) return {0, 0.0};
  s = std::clamp(s, 0.0, 1.0);
  const auto it = std::upper_bound(fraction.begin(), fraction.end(), s);
  std::size_t i = it == fraction.begin() ? 0 : static_cast<std::size_t>(it - fraction.begin()) - 1;
  i = std::min(i, points.size() - 2);
  const double span = fraction[i + 1] - fraction[i];
  const double w = span > 0.0 ? std::clamp((s - fraction[i]) / span, 0.0, 1.0) : 0.0;
  return {i, w};
}

std::optional<StructurePath> find_structure_path(const AugmentedGraph& graph, bool source_side, NodePoint from, NodePoint to,
                                                 const std::vector<bool>& allowed, const StructurePathOptions& options) {
  PathGraph pg;
  std::vector<NodeSamples> samples(graph.nodes.size());
  for (BlendNodeId n : graph.nodes.ids()) {
    if (!allowed[n.index()] || !graph.nodes[n].pair) continue;
    const PartGeometry& g = geometry_of(graph.nodes[n], source_side);
    NodeSamples& s = samples[n.index()];
    s.curve = detail::is_curve(g);
    s.e = s.curve ? options.curve_samples : options.sheet_samples;
    const std::size_t e = s.e;
    for (std::size_t i = 0; i < (s.curve ? e : e * e); ++i) {
      const PartCoord c = s.curve ? PartCoord{static_cast<double>(i) / static_cast<double>(e - 1), 0.0}
                                  : PartCoord{static_cast<double>(i / e) / static_cast<double>(e - 1),
                                              static_cast<double>(i % e) / static_cast<double>(e - 1)};
      const std::size_t v = pg.add({n, c}, detail::point_at(g, c));
      if (i == 0) s.first = v;
    }
    if (s.curve) {
      for (std::size_t i = 1; i < e; ++i) pg.link(s.first + i - 1, s.first + i);
    } else {
      for (std::size_t i = 0; i < e; ++i)
        for (std::size_t j = 0; j < e; ++j) {
          const std::size_t v = s.first + i * e + j;
          if (i + 1 < e) pg.link(v, v + e);
          if (j + 1 < e) pg.link(v, v + 1);
          if (i + 1 < e && j + 1 < e) pg.link(v, v + e + 1);
          if (i + 1 < e && j > 0) pg.link(v, v + e - 1);
        }
    }
  }
  // An extra point on a node joins the samples around it (bracketing pair / the four cell corners).
  const auto attach = [&](NodePoint p) {
    const NodeSamples& s = samples[p.node.index()];
    const std::size_t v = pg.add(p, detail::point_at(geometry_of(graph.nodes[p.node], source_side), p.at));
    const auto cell = [&](double x) {
      const double scaled = std::clamp(x, 0.0, 1.0) * static_cast<double>(s.e - 1);
      const std::size_t lo = std::min(static_cast<std::size_t>(scaled), s.e - 2);
      return lo;
    };
    if (s.curve) {
      const std::size_t i = cell(p.at.u);
      pg.link(v, s.first + i);
      pg.link(v, s.first + i + 1);
    } else {
      const std::size_t i = cell(p.at.u), j = cell(p.at.v);
      for (std::size_t di = 0; di < 2; ++di)
        for (std::size_t dj = 0; dj < 2; ++dj) pg.link(v, s.first + (i + di) * s.e + j + dj);
    }
    return v;
  };
  const std::size_t start = attach(from);
  const std::size_t goal = attach(to);
  for (const AugmentedEdge& e : graph.edges) {
    const EdgeSide& side = source_side ? e.source : e.target;
    if (!side.present || !allowed[e.a.index()] || !allowed[e.b.index()] || !graph.nodes[e.a].pair || !graph.nodes[e.b].pair)
      continue;
    const std::size_t va = attach({e.a, side.common_a});
    const std::size_t vb = attach({e.b, side.common_b});
    pg.link(va, vb, side.delta.norm());
  }
  const auto route = pg.shortest(start, goal);
  if (!route) return std::nullopt;
  StructurePath path;
  double total = 0.0;
  std::vector<double> cumulative;
  for (std::size_t k = 0; k < route->size(); ++k) {
    const Vertex& v = pg.vertex((*route)[k]);
    if (k > 0) total += (v.position - pg.vertex((*route)[k - 1]).position).norm();
    path.points.push_back(v.point);
    cumulative.push_back(total);
  }
  path.length = total;
  for (double c : cumulative) path.fraction.push_back(total > 0.0 ? c / total : 0.0);
  if (path.points.size() == 1) {
    path.points.push_back(path.points.front());
    path.fraction = {0.0, 1.0};
  }
  return path;
}

}  // namespace topomorph
