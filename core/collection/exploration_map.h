// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the exploration map of a collection (thesis §5.2, "Shape exploration of topologically
// diverse sets"): the shapes embedded in the plane by classical MDS of their distance matrix, and the
// Delaunay edges of the embedded points that join similar enough shapes (the blending paths offered).
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "core/collection/classical_mds.h"
#include "core/collection/distance_matrix.h"

namespace topomorph {

struct ExplorationMapOptions {
  MdsOptions embedding{};
  /// A Delaunay edge (i, j) is kept when d(i, j) ≤ max_edge_distance (thesis: "only those edges with
  /// similarity greater than that of a specified threshold", with similarity falling as distance
  /// grows). +∞ keeps every edge whose pair is not missing.
  double max_edge_distance = std::numeric_limits<double>::infinity();
  /// q ∈ [0, 1]: an edge is also dropped when its distance is above the q-quantile of the distances
  /// of the triangulation's edges (the edge at index ⌊q · m⌋ of the m measured edges in ascending
  /// distance, clamped to the last; 0.5 = the upper median). A threshold relative to the collection's
  /// own edges, so it needs no units: at 0.5 every kept edge of the default benchmark joins two shapes
  /// of one category, on seed 1 too (topomorph_analyze_bench quality). 1 (default) keeps them all.
  double max_edge_quantile = 1.0;
};

/// One edge of the map between shapes a < b, with their distance in the input matrix.
struct MapEdge {
  std::size_t a = 0, b = 0;
  double distance = 0.0;
  bool operator==(const MapEdge&) const = default;
};

struct ExplorationMap {
  MdsResult embedding;                  ///< per shape, its 2-D position
  double stress = 0.0;                  ///< kruskal_stress() of the embedding
  std::vector<MapEdge> edges;           ///< kept Delaunay edges, ascending (a, b)
  std::size_t delaunay_edge_count = 0;  ///< edges of the triangulation before the threshold
  /// The distance threshold applied: min(max_edge_distance, the max_edge_quantile quantile).
  double edge_threshold = std::numeric_limits<double>::infinity();
  /// Per shape, the shape whose map vertex it shares (itself, or the lowest index embedded at the
  /// very same position; such shapes get no edges of their own).
  std::vector<std::size_t> representative;
};

/// Embeds the collection by embed_mds(), measures its stress, triangulates the embedded points
/// (delaunay_edges) and keeps the edges whose pair distance is at most the threshold (an edge whose
/// pair is missing is dropped).
/// \param d  n × n symmetric distances
/// \throw InvalidInput when max_edge_distance is NaN or negative, max_edge_quantile ∉ [0, 1]; as embed_mds()
[[nodiscard]] ExplorationMap exploration_map(const DistanceMatrix& d, const ExplorationMapOptions& options = {});

}  // namespace topomorph
