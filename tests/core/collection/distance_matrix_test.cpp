// SPDX-License-Identifier: GPL-3.0-or-later
// The distance matrix value type: validation, the symmetric view, missing pairs.
#include "core/collection/distance_matrix.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/common/errors.h"

namespace topomorph {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(DistanceMatrix, StartsWithEveryPairMissing) {
  const DistanceMatrix d(3);
  EXPECT_EQ(d.size(), 3u);
  EXPECT_EQ(d(1, 1), 0.0);
  EXPECT_TRUE(d.is_missing(0, 2));
  EXPECT_EQ(d.missing_count(), 6u);
  EXPECT_FALSE(d.largest_finite().has_value());
}

TEST(DistanceMatrix, ValidatesEntriesNamingThePair) {
  EXPECT_THROW(DistanceMatrix(2, {0, 1, 1}), InvalidInput);
  EXPECT_THAT(
      [] {
        (void)DistanceMatrix(2, {0, -1, 1, 0});
      },
      ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("(0, 1)")));
  EXPECT_THAT(
      [] {
        (void)DistanceMatrix(2, {0, 1, std::numeric_limits<double>::infinity(), 0});
      },
      ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("(1, 0)")));
  EXPECT_THAT(
      [] {
        (void)DistanceMatrix(2, {0.5, 1, 1, 0});
      },
      ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("diagonal")));
  const DistanceMatrix ok(2, {kNaN, 1, kNaN, 0});
  EXPECT_EQ(ok(0, 0), 0.0);
  EXPECT_TRUE(ok.is_missing(1, 0));
  DistanceMatrix d(2);
  EXPECT_THROW(d.set(0, 0, 1.0), InvalidInput);
  EXPECT_THROW(d.set(0, 2, 1.0), InvalidInput);
  EXPECT_THROW(d.set(0, 1, -0.1), InvalidInput);
}

TEST(DistanceMatrix, SymmetrizedCombinesBothDirections) {
  const DistanceMatrix directed(3, {0, 1, kNaN,  //
                                    3, 0, kNaN,  //
                                    5, kNaN, 0});
  EXPECT_EQ(directed.first_asymmetry(), (std::pair<std::size_t, std::size_t>{0, 1}));
  const DistanceMatrix lower = symmetrized(directed);
  EXPECT_EQ(lower(0, 1), 1.0);
  EXPECT_EQ(lower(1, 0), 1.0);
  EXPECT_EQ(lower(0, 2), 5.0);  // only one direction present: that one
  EXPECT_TRUE(lower.is_missing(1, 2));
  EXPECT_FALSE(lower.first_asymmetry().has_value());
  EXPECT_EQ(symmetrized(directed, Symmetrization::Max)(1, 0), 3.0);
  EXPECT_EQ(symmetrized(directed, Symmetrization::Mean)(0, 1), 2.0);
}

TEST(DistanceMatrix, MissingPairsFollowThePolicy) {
  DistanceMatrix d(3);
  d.set_symmetric(0, 1, 0.25);
  d.set_symmetric(0, 2, 0.75);
  EXPECT_EQ(missing_fill(d, MissingDistance::LargestFinite), 0.75);
  EXPECT_THAT([&] { (void)missing_fill(d, MissingDistance::Reject); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("(1, 2)")));
  d.set_symmetric(1, 2, 0.5);
  EXPECT_EQ(missing_fill(d, MissingDistance::Reject), 0.0);
  EXPECT_THROW((void)missing_fill(DistanceMatrix(2), MissingDistance::LargestFinite), InvalidInput);
}

TEST(DistanceMatrix, RequireSymmetricNamesTheFirstAsymmetricPair) {
  DistanceMatrix d(3);
  d.set_symmetric(0, 1, 1.0);
  d.set_symmetric(0, 2, 1.0);
  d.set(1, 2, 2.0);
  EXPECT_THAT([&] { require_symmetric(d, "k_medoids"); },
              ::testing::ThrowsMessage<InvalidInput>(
                  ::testing::AllOf(::testing::HasSubstr("k_medoids"), ::testing::HasSubstr("(1, 2)"))));
  d.set(2, 1, 2.0);
  EXPECT_NO_THROW(require_symmetric(d, "k_medoids"));
}

}  // namespace
}  // namespace topomorph
