// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: how much a pair's correspondence is trusted in the co-analysis part graph (thesis
// §3.6.2): a similarity of the two shapes that falls with their collection distance.
#pragma once

#include <cstddef>
#include <span>

#include "core/collection/distance_matrix.h"

namespace topomorph {

/// The weight exp(−d / scale) of a pair at distance d: 1 for identical shapes, e⁻¹ at the set's
/// median distance. A similar pair's correspondence is more likely right (the thesis' distance is
/// the correspondence's own cost), so its part links weigh more in the part graph.
struct PairSimilarity {
  double scale = 1.0;  ///< > 0, same units as the distances
  /// The weight of a pair at distance d ≥ 0; 0 for NaN or +∞ (a missing pair carries no link).
  [[nodiscard]] double operator()(double distance) const;
};

/// The similarity whose scale is the median distance over the unordered pairs of `members` (the
/// upper median for an even count; missing pairs left out), at least 1e-12 so a set of identical
/// shapes still gets finite weights; scale 1 when no pair is measured. Against unweighted links it
/// raises the mean coarse precision of GeoTopo's per-category part classes from 0.908 to 0.943 on
/// the default benchmark (seed 2026) and from 0.896 to 0.908 on seed 1 (topomorph_analyze_bench
/// quality [--unweighted-links]). O(m²) time and m(m − 1)/2 doubles for m members.
/// \param members  indices into d, each < d.size()
/// \throw InvalidInput naming a member outside d
[[nodiscard]] PairSimilarity pair_similarity(const DistanceMatrix& d, std::span<const std::size_t> members);

}  // namespace topomorph
