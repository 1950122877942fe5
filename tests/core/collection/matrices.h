// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: distance matrices for the collection analyses, built in code.
#pragma once

#include <cstdint>
#include <vector>

#include "core/collection/distance_matrix.h"
#include "core/common/math.h"
#include "core/common/rng.h"

namespace topomorph::testing {

/// Euclidean distances of 2-D points.
inline DistanceMatrix planar_distances(const std::vector<Vec2>& points) {
  DistanceMatrix d(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j) d.set_symmetric(i, j, (points[i] - points[j]).norm());
  return d;
}

/// A symmetric matrix of independent uniform distances in [lo, hi) (not Euclidean, no ties).
inline DistanceMatrix random_distances(std::size_t n, std::uint64_t seed, double lo = 0.1, double hi = 1.0) {
  Rng rng(seed);
  DistanceMatrix d(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) d.set_symmetric(i, j, rng.uniform(lo, hi));
  return d;
}

/// `clusters` groups of `size` points each, around centres 10 apart, with unit-scale jitter: shape
/// i belongs to group i / size.
inline std::vector<Vec2> clustered_points(std::size_t clusters, std::size_t size, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec2> out;
  for (std::size_t c = 0; c < clusters; ++c)
    for (std::size_t k = 0; k < size; ++k)
      out.emplace_back(10.0 * static_cast<double>(c % 3) + rng.normal(), 10.0 * static_cast<double>(c / 3) + rng.normal());
  return out;
}

}  // namespace topomorph::testing
