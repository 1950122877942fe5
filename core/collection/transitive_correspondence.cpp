// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: transitive shape correspondence.
#include "core/collection/transitive_correspondence.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/errors.h"

namespace topomorph {

std::vector<PartPair> compose_correspondences(const std::vector<PartPair>& ab, const std::vector<PartPair>& bc) {
  // Join on the middle shape's part: bc sorted by its b part, each ab pair meets the range of its b.
  std::vector<PartPair> by_middle = bc;
  std::sort(by_middle.begin(), by_middle.end());
  std::vector<PartPair> out;
  for (const auto& [p, q] : ab) {
    auto it = std::lower_bound(by_middle.begin(), by_middle.end(), PartPair{q, PartId(std::uint32_t{0})});
    for (; it != by_middle.end() && it->first == q; ++it) out.emplace_back(p, it->second);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool chooses_bridge(double direct_distance, const BridgePath& bridge, const TransitiveOptions& options) {
  TOPOMORPH_CHECK(options.path_ratio >= 0.0, "transitive_correspondence: path_ratio must be ≥ 0");
  TOPOMORPH_CHECK(options.poor_distance >= 0.0, "transitive_correspondence: poor_distance must be ≥ 0");
  if (!bridge.found()) return false;
  return std::isnan(direct_distance) ||
         (direct_distance >= options.poor_distance && bridge.cost < options.path_ratio * direct_distance);
}

std::vector<PartPair> compose_along(const BridgePath& path, const CorrespondenceLookup& lookup) {
  if (!path.found()) return {};
  const std::vector<std::size_t>& shapes = path.shapes;
  std::vector<PartPair> composed = lookup(shapes[0], shapes[1]);
  for (std::size_t k = 1; k + 1 < shapes.size(); ++k)
    composed = compose_correspondences(composed, lookup(shapes[k], shapes[k + 1]));
  std::sort(composed.begin(), composed.end());
  composed.erase(std::unique(composed.begin(), composed.end()), composed.end());
  return composed;
}

TransitiveCorrespondence transitive_correspondence(const DistanceMatrix& d, const BridgeGraph& graph, std::size_t source,
                                                   std::size_t target, const CorrespondenceLookup& lookup,
                                                   const TransitiveOptions& options) {
  TOPOMORPH_CHECK(graph.size() == d.size(), "transitive_correspondence: the bridge graph has " + std::to_string(graph.size()) +
                                                " shapes, the distance matrix " + std::to_string(d.size()));
  TOPOMORPH_CHECK(options.path_ratio >= 0.0, "transitive_correspondence: path_ratio must be ≥ 0");
  TOPOMORPH_CHECK(options.poor_distance >= 0.0, "transitive_correspondence: poor_distance must be ≥ 0");
  TransitiveCorrespondence out;
  out.source = source;
  out.target = target;
  out.bridge = find_bridge(graph, source, target, options.max_hops);
  out.direct_distance = d(source, target);
  if (!std::isnan(out.direct_distance)) {
    std::vector<PartPair> direct = lookup(source, target);
    std::sort(direct.begin(), direct.end());
    direct.erase(std::unique(direct.begin(), direct.end()), direct.end());
    out.direct = std::move(direct);
  }
  out.composed = compose_along(out.bridge, lookup);
  out.is_transitive = chooses_bridge(out.direct_distance, out.bridge, options);
  return out;
}

}  // namespace topomorph
