// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the exploration map of a collection.
#include "core/collection/exploration_map.h"

#include <cmath>

#include "core/common/errors.h"
#include "core/geometry/cgal/delaunay_2.h"

namespace topomorph {

ExplorationMap exploration_map(const DistanceMatrix& d, const ExplorationMapOptions& options) {
  TOPOMORPH_CHECK(options.max_edge_distance >= 0.0, "exploration_map: max_edge_distance must be ≥ 0");
  ExplorationMap out;
  out.embedding = embed_mds(d, options.embedding);
  out.stress = kruskal_stress(d, out.embedding.points);
  const DelaunayEdges triangulation = delaunay_edges(out.embedding.points);
  out.delaunay_edge_count = triangulation.edges.size();
  out.representative = triangulation.representative;
  for (const auto& [a, b] : triangulation.edges) {
    const double distance = d(a, b);
    if (!std::isnan(distance) && distance <= options.max_edge_distance) out.edges.push_back({a, b, distance});
  }
  return out;
}

}  // namespace topomorph
