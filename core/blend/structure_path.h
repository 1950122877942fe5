// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: paths over the structure — a discrete geodesic over the curves and sheets of a graph,
// crossing from part to part at contacts (the code's GraphDistance; thesis Fig. 4.5b, Fig. 4.7).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/blend/augmented_graph.h"

namespace topomorph {

/// A point on a node: a coordinate in the node's common parametrisation.
struct NodePoint {
  BlendNodeId node;
  PartCoord at;
  bool operator==(const NodePoint&) const = default;
};

/// A path as waypoints on nodes, with the fraction of arc length reached at each (0 at the first,
/// 1 at the last). Positions are re-evaluated on the current geometry of the nodes, so a path found
/// on one input still runs over the parts of an in-between.
struct StructurePath {
  std::vector<NodePoint> points;
  std::vector<double> fraction;  ///< same size as points, non-decreasing, 0 → 1
  double length = 0.0;           ///< metres, on the geometry it was found on

  /// The segment holding arc-length fraction s ∈ [0, 1]: waypoint index i (< points.size() − 1, or 0
  /// for a one-point path) and the weight w of waypoint i + 1.
  [[nodiscard]] std::pair<std::size_t, double> locate(double s) const;
};

/// Sampling of the path graph: points per curve and per sheet side.
struct StructurePathOptions {
  std::size_t curve_samples = 17;
  std::size_t sheet_samples = 9;
};

/// The shortest path from `from` to `to` over the nodes marked in `allowed`, on one side's geometry
/// (the pair geometry of each node, source or target), moving along parts and across that side's
/// edges between allowed nodes (an edge costs its contact gap). Dijkstra on samples of every allowed
/// part plus the contact and end points. nullopt when `to` cannot be reached.
/// \pre from.node and to.node are allowed and have a pair geometry.
[[nodiscard]] std::optional<StructurePath> find_structure_path(const AugmentedGraph& graph, bool source_side, NodePoint from,
                                                               NodePoint to, const std::vector<bool>& allowed,
                                                               const StructurePathOptions& options = {});

}  // namespace topomorph
