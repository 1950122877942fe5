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
  /// Per shape, the shape whose map vertex it shares (itself, or the lowest index embedded at the
  /// very same position; such shapes get no edges of their own).
  std::vector<std::size_t> representative;
};

/// Embeds the collection by embed_mds(), measures its stress, triangulates the embedded points
/// (delaunay_edges) and keeps the edges whose pair distance is at most max_edge_distance (an edge
/// whose pair is missing is dropped).
/// \param d  n × n symmetric distances
/// \throw InvalidInput when max_edge_distance is NaN or negative; as embed_mds()
[[nodiscard]] ExplorationMap exploration_map(const DistanceMatrix& d, const ExplorationMapOptions& options = {});

}  // namespace topomorph
