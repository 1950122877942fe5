// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the exploration map of a collection.
#include "core/collection/exploration_map.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/errors.h"
#include "core/geometry/cgal/delaunay_2.h"

namespace topomorph {

ExplorationMap exploration_map(const DistanceMatrix& d, const ExplorationMapOptions& options) {
  TOPOMORPH_CHECK(options.max_edge_distance >= 0.0, "exploration_map: max_edge_distance must be ≥ 0");
  TOPOMORPH_CHECK(options.max_edge_quantile >= 0.0 && options.max_edge_quantile <= 1.0,
                  "exploration_map: max_edge_quantile must be in [0, 1]");
  ExplorationMap out;
  out.embedding = embed_mds(d, options.embedding);
  out.stress = kruskal_stress(d, out.embedding.points);
  const DelaunayEdges triangulation = delaunay_edges(out.embedding.points);
  out.delaunay_edge_count = triangulation.edges.size();
  out.representative = triangulation.representative;
  std::vector<double> measured;
  for (const auto& [a, b] : triangulation.edges)
    if (!std::isnan(d(a, b))) measured.push_back(d(a, b));
  out.edge_threshold = options.max_edge_distance;
  if (options.max_edge_quantile < 1.0 && !measured.empty()) {
    const std::size_t at =
        std::min(measured.size() - 1, static_cast<std::size_t>(options.max_edge_quantile * static_cast<double>(measured.size())));
    std::nth_element(measured.begin(), measured.begin() + static_cast<std::ptrdiff_t>(at), measured.end());
    out.edge_threshold = std::min(out.edge_threshold, measured[at]);
  }
  for (const auto& [a, b] : triangulation.edges) {
    const double distance = d(a, b);
    if (!std::isnan(distance) && distance <= out.edge_threshold) out.edges.push_back({a, b, distance});
  }
  return out;
}

}  // namespace topomorph
