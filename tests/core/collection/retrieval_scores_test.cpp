// SPDX-License-Identifier: GPL-3.0-or-later
// Nearest-neighbour accuracy and precision at k.
#include "core/collection/retrieval_scores.h"

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "tests/core/collection/matrices.h"

namespace topomorph {
namespace {

TEST(RetrievalScore, IsPerfectWhenCategoriesAreTightClusters) {
  const DistanceMatrix d = testing::planar_distances(testing::clustered_points(3, 6, 7));
  std::vector<std::string> categories;
  for (std::size_t i = 0; i < 18; ++i) categories.push_back("c" + std::to_string(i / 6));
  const RetrievalScore r = score_retrieval(d, categories);
  ASSERT_EQ(r.categories.size(), 3u);
  EXPECT_EQ(r.categories[1].category, "c1");
  EXPECT_EQ(r.categories[1].queries, 6u);
  EXPECT_DOUBLE_EQ(r.all.nearest_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(r.all.precision_at_k, 1.0);
  EXPECT_EQ(r.all.queries, 18u);
}

TEST(RetrievalScore, CountsWrongNeighboursAndSkipsMissingPairs) {
  // Points on a line: a0 = 0, a1 = 1, b0 = 1.5, b1 = 5. Query a1's nearest is b0 (0.5), a0 (1).
  const DistanceMatrix d = testing::planar_distances({{0, 0}, {1, 0}, {1.5, 0}, {5, 0}});
  const std::vector<std::string> categories{"a", "a", "b", "b"};
  const RetrievalScore r = score_retrieval(d, categories, {.k = 2});
  // 1-NN: a0 → a1 yes; a1 → b0 no; b0 → a1 no; b1 → b0 yes.
  EXPECT_DOUBLE_EQ(r.all.nearest_accuracy, 0.5);
  // P@2: a0 {a1, b0} 1/2; a1 {b0, a0} 1/2; b0 {a1, a0} 0; b1 {b0, a1} 1/2.
  EXPECT_DOUBLE_EQ(r.categories[0].precision_at_k, 0.5);
  EXPECT_DOUBLE_EQ(r.categories[1].precision_at_k, 0.25);
  EXPECT_EQ(r.nearest[1], 2u);

  DistanceMatrix holes = d;
  holes.set_symmetric(1, 2, std::numeric_limits<double>::quiet_NaN());  // a1 and b0 never retrieve each other
  const RetrievalScore h = score_retrieval(holes, categories, {.k = 2});
  EXPECT_EQ(h.nearest[1], 0u);
  EXPECT_EQ(h.nearest[2], 0u);
  EXPECT_DOUBLE_EQ(h.all.nearest_accuracy, 0.75);
}

TEST(RetrievalScore, TiesGoToTheLowerIndexAndUnlabelledShapesAreNoQueries) {
  DistanceMatrix d(3);
  d.set_symmetric(0, 1, 1.0);
  d.set_symmetric(0, 2, 1.0);
  d.set_symmetric(1, 2, 2.0);
  const RetrievalScore r = score_retrieval(d, {"x", "", "x"}, {.k = 1});
  EXPECT_EQ(r.nearest[0], 1u);
  EXPECT_EQ(r.all.queries, 2u);
  EXPECT_DOUBLE_EQ(r.all.nearest_accuracy, 0.5);  // 0 retrieves the unlabelled 1 (wrong), 2 retrieves 0
}

TEST(RetrievalScore, RejectsMismatchedLabelsAndZeroK) {
  const DistanceMatrix d(2);
  EXPECT_THROW((void)score_retrieval(d, {"a"}), InvalidInput);
  EXPECT_THROW((void)score_retrieval(d, {"a", "b"}, {.k = 0}), InvalidInput);
}

}  // namespace
}  // namespace topomorph
