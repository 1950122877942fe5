// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the synthetic workload of the collection analyses at scale.
#include "core/synthetic/scale_workload.h"

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/common/rng.h"

namespace topomorph {
namespace {

constexpr std::size_t kDims = 6;
using Point = std::array<double, kDims>;

std::vector<Point> scale_points(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Point> centre(kScaleTypes), point(n);
  for (Point& c : centre)
    for (double& x : c) x = rng.uniform(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < kDims; ++k) point[i][k] = centre[i % kScaleTypes][k] + 0.15 * rng.normal();
  return point;
}

double euclidean(const Point& a, const Point& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < kDims; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s);
}

}  // namespace

DistanceMatrix scale_distance_matrix(std::size_t n, std::uint64_t seed) {
  const auto point = scale_points(n, seed);
  Rng rng(seed + 1);
  DistanceMatrix d(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double v = rng.chance(0.001) ? std::numeric_limits<double>::quiet_NaN()
                                         : euclidean(point[i], point[j]) * (1.0 + 0.1 * rng.uniform());
      d.set_symmetric(i, j, v);
    }
  return d;
}

void for_each_scale_correspondence(std::size_t n, std::uint64_t seed, const ScaleCorrespondenceSink& sink) {
  const auto point = scale_points(n, seed);
  Rng rng(seed + 2);
  std::vector<PartPair> pairs;
  constexpr auto kLastPart = static_cast<int>(kScaleParts) - 1;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      pairs.clear();
      for (std::uint32_t c = 0; c < kScaleParts / 2; ++c)
        for (std::uint32_t a = 0; a < 2; ++a) {
          const std::uint32_t b = rng.chance(0.1) ? static_cast<std::uint32_t>(rng.uniform_int(0, kLastPart))
                                                  : 2 * c + static_cast<std::uint32_t>(rng.uniform_int(0, 1));
          pairs.emplace_back(PartId(2 * c + a), PartId(b));
        }
      sink(i, j, pairs, std::exp(-euclidean(point[i], point[j]) / 0.5));
    }
}

}  // namespace topomorph
