// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: bridge shapes between two shapes of a collection (thesis §3.6.1, "Transitive shape
// correspondence": "a third shape S that can serve as a bridge or transition between two
// significantly dissimilar shapes"): the cheapest path of a few hops in the distance graph.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "core/collection/distance_matrix.h"

namespace topomorph {

struct BridgeGraphOptions {
  /// Out-edges kept per shape: its nearest shapes by d (ties: lower index); 0 keeps every pair.
  /// Bridges worth taking run through near neighbours, and 16 per shape keeps the graph at 16 n
  /// edges (1.6·10⁵ at n = 10⁴) instead of n².
  std::size_t neighbours = 16;
};

/// One directed edge of the distance graph.
struct BridgeEdge {
  std::size_t to = 0;
  double distance = 0.0;
  bool operator==(const BridgeEdge&) const = default;
};

/// The sparse distance graph bridge searches run on, built once per matrix (precompute once, query
/// many pairs). Missing pairs are no edges. Immutable; safe to share across threads.
class BridgeGraph {
 public:
  /// O(n² log neighbours) time, O(n · neighbours) memory. d may be directed: edge i → j weighs d(i, j).
  explicit BridgeGraph(const DistanceMatrix& d, const BridgeGraphOptions& options = {});
  [[nodiscard]] std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  /// Out-edges of shape i, ascending distance (ties: lower index). \pre i < size()
  [[nodiscard]] std::span<const BridgeEdge> edges(std::size_t i) const;

 private:
  std::vector<std::size_t> offsets_;
  std::vector<BridgeEdge> edges_;
};

/// A path source → bridges → target with its summed edge distance.
struct BridgePath {
  std::vector<std::size_t> shapes;                        ///< source, bridge shapes, target; empty when no bridge exists
  double cost = std::numeric_limits<double>::infinity();  ///< Σ of the path's edge distances
  [[nodiscard]] bool found() const { return !shapes.empty(); }
  [[nodiscard]] std::size_t hops() const { return shapes.empty() ? 0 : shapes.size() - 1; }
  bool operator==(const BridgePath&) const = default;
};

/// The cheapest path from `source` to `target` of 2 ≤ hops ≤ max_hops whose bridge shapes are
/// distinct and differ from both ends (the direct edge is no bridge). Hop-limited Bellman–Ford:
/// max_hops rounds of relaxation, equivalent to Dijkstra over (shape, hops) states for these
/// non-negative weights; a walk that repeats a bridge shape can be shortened without losing a hop
/// below 2, so the cheapest walk found is a simple path. Ties: the first path found (fewer hops,
/// then lower indices). O(max_hops · edges) per query.
/// \throw InvalidInput when source or target ≥ size(), source == target, or max_hops < 2
[[nodiscard]] BridgePath find_bridge(const BridgeGraph& graph, std::size_t source, std::size_t target, std::size_t max_hops = 3);

}  // namespace topomorph
