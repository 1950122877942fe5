// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: bridge paths in the distance graph of a collection.
#include "core/collection/bridge_paths.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {

[[maybe_unused]] bool is_simple(std::vector<std::size_t> path) {
  std::sort(path.begin(), path.end());
  return std::adjacent_find(path.begin(), path.end()) == path.end();
}

}  // namespace

BridgeGraph::BridgeGraph(const DistanceMatrix& d, const BridgeGraphOptions& options) {
  const std::size_t n = d.size();
  offsets_.reserve(n + 1);
  offsets_.push_back(0);
  std::vector<BridgeEdge> row;
  const auto closer = [](const BridgeEdge& a, const BridgeEdge& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.to < b.to);
  };
  for (std::size_t i = 0; i < n; ++i) {
    row.clear();
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && !d.is_missing(i, j)) row.push_back({j, d(i, j)});
    const std::size_t keep = options.neighbours == 0 ? row.size() : std::min(row.size(), options.neighbours);
    std::partial_sort(row.begin(), row.begin() + static_cast<std::ptrdiff_t>(keep), row.end(), closer);
    edges_.insert(edges_.end(), row.begin(), row.begin() + static_cast<std::ptrdiff_t>(keep));
    offsets_.push_back(edges_.size());
  }
}

std::span<const BridgeEdge> BridgeGraph::edges(std::size_t i) const {
  return {edges_.data() + offsets_[i], offsets_[i + 1] - offsets_[i]};
}

BridgePath find_bridge(const BridgeGraph& graph, std::size_t source, std::size_t target, std::size_t max_hops) {
  const std::size_t n = graph.size();
  TOPOMORPH_CHECK(source < n && target < n, "find_bridge: shape " + std::to_string(std::max(source, target)) + " outside the " +
                                                std::to_string(n) + " shapes");
  TOPOMORPH_CHECK(source != target, "find_bridge: source and target are the same shape " + std::to_string(source));
  TOPOMORPH_CHECK(max_hops >= 2, "find_bridge: a bridge needs max_hops ≥ 2 (got " + std::to_string(max_hops) + ")");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // cost[h][v]: cheapest walk source → v of exactly h hops whose inner shapes avoid source and target.
  std::vector<std::vector<double>> cost(max_hops + 1, std::vector<double>(n, kInf));
  std::vector<std::vector<std::size_t>> previous(max_hops + 1, std::vector<std::size_t>(n, n));
  cost[0][source] = 0.0;
  for (std::size_t h = 1; h <= max_hops; ++h) {
    for (std::size_t u = 0; u < n; ++u) {
      const double base = cost[h - 1][u];
      if (base == kInf) continue;
      if (h > 1 && u == target) continue;  // the target ends a path; it is never a bridge
      for (const BridgeEdge& e : graph.edges(u)) {
        if (e.to == source) continue;
        if (h == 1 && e.to == target) continue;  // the direct edge is not a bridge
        const double c = base + e.distance;
        if (c < cost[h][e.to]) {
          cost[h][e.to] = c;
          previous[h][e.to] = u;
        }
      }
    }
  }
  BridgePath best;
  std::size_t best_hops = 0;
  for (std::size_t h = 2; h <= max_hops; ++h)
    if (cost[h][target] < best.cost) {
      best.cost = cost[h][target];
      best_hops = h;
    }
  if (best_hops == 0) return {};
  std::vector<std::size_t> walk(best_hops + 1);
  walk[best_hops] = target;
  for (std::size_t h = best_hops; h > 0; --h) walk[h - 1] = previous[h][walk[h]];
  // A repeated bridge shape would leave a walk of fewer (still ≥ 2) hops and no greater cost, which
  // the strict comparisons above prefer, so the walk is a simple path.
  assert(is_simple(walk) && "a bridge path never repeats a shape");
  best.shapes = std::move(walk);
  return best;
}

}  // namespace topomorph
