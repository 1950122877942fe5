// SPDX-License-Identifier: GPL-3.0-or-later
// Topological medoids and k-medoids (PAM BUILD + FastPAM1 SWAP) against naive PAM.
#include "core/collection/medoids.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "core/collection/k_medoids.h"
#include "core/common/errors.h"
#include "tests/core/collection/matrices.h"

namespace topomorph {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Medoid, PicksTheSmallestDistanceSum) {
  // Points on a line at 0, 1, 2, 10: sums 13, 11, 11, 27 → tie between 1 and 2 goes to 1.
  const DistanceMatrix d = testing::planar_distances({{0, 0}, {1, 0}, {2, 0}, {10, 0}});
  const Medoid m = medoid(d, {0, 1, 2, 3});
  EXPECT_EQ(m.shape, 1u);
  EXPECT_DOUBLE_EQ(m.distance_sum, 11.0);
  EXPECT_EQ(m.members, 4u);
  EXPECT_EQ(medoid(d, {3, 2}).shape, 2u);
  EXPECT_EQ(medoid(d, {3}).shape, 3u);
}

TEST(Medoid, MissingPairsCountAsTheLargestDistanceOrAreRejected) {
  DistanceMatrix d = testing::planar_distances({{0, 0}, {1, 0}, {2, 0}, {10, 0}});
  d.set_symmetric(1, 2, kNaN);  // 1 and 2 now each pay 10 for the missing pair
  const Medoid m = medoid(d, {0, 1, 2, 3});
  EXPECT_EQ(m.shape, 0u);  // sums: 0 → 13, 1 → 1 + 10 + 9 = 20, 2 → 2 + 10 + 8 = 20
  EXPECT_EQ(m.missing, 0u);
  EXPECT_EQ(medoid(d, {1, 2}).missing, 1u);
  EXPECT_THAT(
      [&] {
        (void)medoid(d, {0, 1, 2}, {.missing = MissingDistance::Reject});
      },
      ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("(1, 2)")));
  EXPECT_NO_THROW((void)medoid(d, {0, 1, 3}, {.missing = MissingDistance::Reject}));  // the missing pair is outside the set
}

TEST(Medoid, RejectsEmptyRepeatedAndOutOfRangeMembers) {
  const DistanceMatrix d = testing::random_distances(4, 1);
  EXPECT_THROW((void)medoid(d, {}), InvalidInput);
  EXPECT_THROW((void)medoid(d, {1, 1}), InvalidInput);
  EXPECT_THROW((void)medoid(d, {0, 4}), InvalidInput);
}

TEST(Medoid, PerGroupAndPerLabel) {
  const DistanceMatrix d = testing::planar_distances(testing::clustered_points(2, 5, 3));
  std::vector<std::size_t> group(10);
  std::vector<std::string> labels(10);
  for (std::size_t i = 0; i < 10; ++i) {
    group[i] = i / 5;
    labels[i] = i < 5 ? "chair" : "table";
  }
  labels[9] = "";  // unlabelled: left out of the table set
  group[9] = kNoGroup;
  const std::vector<Medoid> by_group = group_medoids(d, group);
  const std::vector<LabelMedoid> by_label = label_medoids(d, labels);
  ASSERT_EQ(by_group.size(), 2u);
  ASSERT_EQ(by_label.size(), 2u);
  EXPECT_EQ(by_label[1].label, "table");
  EXPECT_EQ(by_label[1].medoid, by_group[1]);
  EXPECT_EQ(by_group[1].members, 4u);
  EXPECT_EQ(by_group[0], medoid(d, {0, 1, 2, 3, 4}));
  EXPECT_THROW((void)group_medoids(d, std::vector<std::size_t>(10, 1)), InvalidInput);  // group 0 empty
}

// Naive PAM: BUILD as the paper, SWAP evaluating every (medoid, non-medoid) exchange from scratch.
std::vector<std::size_t> naive_pam(const DistanceMatrix& d, std::size_t k) {
  const std::size_t n = d.size();
  const auto cost = [&](const std::vector<std::size_t>& medoids) {
    double total = 0.0;
    for (std::size_t o = 0; o < n; ++o) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t m : medoids) best = std::min(best, d(o, m));
      total += best;
    }
    return total;
  };
  std::vector<std::size_t> medoids;
  for (std::size_t added = 0; added < k; ++added) {
    std::size_t best = n;
    double best_cost = std::numeric_limits<double>::infinity();
    for (std::size_t x = 0; x < n; ++x) {
      if (std::find(medoids.begin(), medoids.end(), x) != medoids.end()) continue;
      std::vector<std::size_t> trial = medoids;
      trial.push_back(x);
      if (const double c = cost(trial); c < best_cost) {
        best_cost = c;
        best = x;
      }
    }
    medoids.push_back(best);
  }
  while (true) {
    const double current = cost(medoids);
    double best_cost = current;
    std::size_t best_slot = k, best_x = n;
    for (std::size_t x = 0; x < n; ++x) {
      if (std::find(medoids.begin(), medoids.end(), x) != medoids.end()) continue;
      for (std::size_t s = 0; s < k; ++s) {
        std::vector<std::size_t> trial = medoids;
        trial[s] = x;
        if (const double c = cost(trial); c < best_cost - 1e-12) {
          best_cost = c;
          best_slot = s;
          best_x = x;
        }
      }
    }
    if (best_x == n) break;
    medoids[best_slot] = best_x;
  }
  std::sort(medoids.begin(), medoids.end());
  return medoids;
}

TEST(KMedoids, TakesTheSameSwapsAsNaivePam) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const DistanceMatrix d = testing::random_distances(25, seed);
    for (std::size_t k : {1, 2, 3, 5}) {
      const KMedoidsResult r = k_medoids(d, {.k = k});
      EXPECT_EQ(r.medoids, naive_pam(d, k)) << "seed " << seed << " k " << k;
      EXPECT_TRUE(r.converged);
      EXPECT_LE(r.cost, r.build_cost);
    }
  }
}

TEST(KMedoids, FindsPlantedClustersAndAssignsEveryShape) {
  const DistanceMatrix d = testing::planar_distances(testing::clustered_points(4, 8, 11));
  const KMedoidsResult r = k_medoids(d, {.k = 4});
  ASSERT_EQ(r.medoids.size(), 4u);
  for (std::size_t c = 0; c < 4; ++c) EXPECT_EQ(r.medoids[c] / 8, c);  // one medoid per planted cluster
  for (std::size_t i = 0; i < 32; ++i) EXPECT_EQ(r.assignment[i], i / 8);
  EXPECT_EQ(k_medoids(d, {.k = 4}).medoids, r.medoids);
}

TEST(KMedoids, EdgeCasesAndBadInput) {
  const DistanceMatrix d = testing::random_distances(6, 5);
  const KMedoidsResult all = k_medoids(d, {.k = 6});
  EXPECT_DOUBLE_EQ(all.cost, 0.0);
  EXPECT_EQ(all.medoids, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_THROW((void)k_medoids(d, {.k = 0}), InvalidInput);
  EXPECT_THROW((void)k_medoids(d, {.k = 7}), InvalidInput);
  DistanceMatrix directed = d;
  directed.set(0, 1, 0.01);
  EXPECT_THROW((void)k_medoids(directed, {.k = 2}), InvalidInput);
  DistanceMatrix holes = d;
  holes.set_symmetric(2, 3, kNaN);
  EXPECT_THROW((void)k_medoids(holes, {.k = 2, .missing = MissingDistance::Reject}), InvalidInput);
  EXPECT_NO_THROW((void)k_medoids(holes, {.k = 2}));
  const KMedoidsResult capped = k_medoids(testing::random_distances(30, 9), {.k = 4, .max_swaps = 0});
  EXPECT_FALSE(capped.converged);
  EXPECT_DOUBLE_EQ(capped.cost, capped.build_cost);
}

}  // namespace
}  // namespace topomorph
