// SPDX-License-Identifier: GPL-3.0-or-later
// Pair similarity weights of the co-analysis part graph.
#include "core/collection/pair_similarity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/common/errors.h"

namespace topomorph {
namespace {

TEST(PairSimilarity, ScaleIsTheMedianDistanceOfTheSet) {
  // Members 0, 1, 2, 4: pairs 1, 2, 4, 3, 5, 6 → sorted 1 2 3 4 5 6, upper median 4. Shape 3 is out.
  DistanceMatrix d(5);
  d.set_symmetric(0, 1, 1);
  d.set_symmetric(0, 2, 2);
  d.set_symmetric(0, 4, 4);
  d.set_symmetric(1, 2, 3);
  d.set_symmetric(1, 4, 5);
  d.set_symmetric(2, 4, 6);
  d.set_symmetric(0, 3, 100);
  const std::vector<std::size_t> members{0, 1, 2, 4};
  const PairSimilarity s = pair_similarity(d, members);
  EXPECT_DOUBLE_EQ(s.scale, 4.0);
  EXPECT_DOUBLE_EQ(s(0.0), 1.0);
  EXPECT_DOUBLE_EQ(s(4.0), std::exp(-1.0));
  EXPECT_EQ(s(std::numeric_limits<double>::quiet_NaN()), 0.0);
  // A missing pair is left out of the median: 1 2 3 5 6 → 3.
  d.set_symmetric(0, 4, std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(pair_similarity(d, members).scale, 3.0);
}

TEST(PairSimilarity, DegenerateSetsGetFiniteWeights) {
  DistanceMatrix zeros(3);
  zeros.set_symmetric(0, 1, 0);
  zeros.set_symmetric(0, 2, 0);
  zeros.set_symmetric(1, 2, 0);
  const std::vector<std::size_t> all{0, 1, 2};
  EXPECT_EQ(pair_similarity(zeros, all).scale, 1e-12);
  EXPECT_EQ(pair_similarity(DistanceMatrix(3), all).scale, 1.0);
  const std::vector<std::size_t> outside{0, 7};
  EXPECT_THROW((void)pair_similarity(zeros, outside), InvalidInput);
}

}  // namespace
}  // namespace topomorph
