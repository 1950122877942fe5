// SPDX-License-Identifier: GPL-3.0-or-later
// The synthetic workload of the scale benchmark: deterministic, with the structure it promises.
#include "core/synthetic/scale_workload.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace topomorph {
namespace {

// Bit for bit (NaN marks missing pairs, and NaN != NaN).
bool same_bits(const DistanceMatrix& a, const DistanceMatrix& b) {
  return a.size() == b.size() && std::memcmp(a.values().data(), b.values().data(), a.values().size() * sizeof(double)) == 0;
}

TEST(ScaleWorkload, MatrixIsDeterministicSymmetricAndClustered) {
  const DistanceMatrix a = scale_distance_matrix(60, 12);
  EXPECT_TRUE(same_bits(a, scale_distance_matrix(60, 12)));
  EXPECT_FALSE(same_bits(a, scale_distance_matrix(60, 13)));
  EXPECT_FALSE(a.first_asymmetry().has_value());
  // Shapes of one type are nearer each other than shapes of different types, on average.
  double same = 0, other = 0;
  std::size_t ns = 0, no = 0;
  for (std::size_t i = 0; i < 60; ++i)
    for (std::size_t j = i + 1; j < 60; ++j) {
      if (a.is_missing(i, j)) continue;
      (i % kScaleTypes == j % kScaleTypes ? same : other) += a(i, j);
      ++(i % kScaleTypes == j % kScaleTypes ? ns : no);
    }
  EXPECT_LT(same / static_cast<double>(ns), 0.5 * other / static_cast<double>(no));
}

TEST(ScaleWorkload, StreamVisitsEveryPairOnceWithMostlyLatentMatches) {
  std::size_t pairs = 0, latent = 0, total = 0;
  std::size_t last_a = 0, last_b = 0;
  for_each_scale_correspondence(30, 12, [&](std::size_t a, std::size_t b, std::span<const PartPair> p, double weight) {
    EXPECT_LT(a, b);
    EXPECT_TRUE(pairs == 0 || a > last_a || (a == last_a && b > last_b));
    last_a = a;
    last_b = b;
    EXPECT_GT(weight, 0.0);
    EXPECT_LE(weight, 1.0);
    EXPECT_EQ(p.size(), kScaleParts);
    for (const auto& [s, t] : p) {
      ASSERT_LT(t.index(), kScaleParts);
      latent += s.index() / 2 == t.index() / 2 ? 1 : 0;
      ++total;
    }
    ++pairs;
  });
  EXPECT_EQ(pairs, 30u * 29 / 2);
  EXPECT_GT(static_cast<double>(latent) / static_cast<double>(total), 0.88);
}

}  // namespace
}  // namespace topomorph
