// SPDX-License-Identifier: GPL-3.0-or-later
// Bridge paths: hop-limited cheapest paths in the distance graph, against brute force.
#include "core/collection/bridge_paths.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/common/errors.h"
#include "tests/core/collection/matrices.h"

namespace topomorph {
namespace {

// Cheapest simple path of 2 .. 3 hops by enumeration.
double brute_force(const DistanceMatrix& d, std::size_t a, std::size_t c) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t x = 0; x < d.size(); ++x) {
    if (x == a || x == c) continue;
    best = std::min(best, d(a, x) + d(x, c));
    for (std::size_t y = 0; y < d.size(); ++y)
      if (y != a && y != c && y != x) best = std::min(best, d(a, x) + d(x, y) + d(y, c));
  }
  return best;
}

TEST(BridgePaths, FindsTheCheapestPathOfTwoOrThreeHops) {
  // 0 — 3 direct is 10; 0-1-3 is 4 + 4; 0-1-2-3 is 4 + 1 + 1 = 6.
  DistanceMatrix d(4);
  d.set_symmetric(0, 1, 4);
  d.set_symmetric(0, 2, 9);
  d.set_symmetric(0, 3, 10);
  d.set_symmetric(1, 2, 1);
  d.set_symmetric(1, 3, 4);
  d.set_symmetric(2, 3, 1);
  const BridgeGraph g(d, {.neighbours = 0});
  const BridgePath three = find_bridge(g, 0, 3, 3);
  EXPECT_EQ(three.shapes, (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_DOUBLE_EQ(three.cost, 6.0);
  EXPECT_EQ(three.hops(), 3u);
  const BridgePath two = find_bridge(g, 0, 3, 2);
  EXPECT_EQ(two.shapes, (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_DOUBLE_EQ(two.cost, 8.0);
}

TEST(BridgePaths, MatchesBruteForceAndNeverRevisits) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const DistanceMatrix d = testing::random_distances(14, seed);
    const BridgeGraph g(d, {.neighbours = 0});
    for (std::size_t a = 0; a < 14; ++a)
      for (std::size_t c = 0; c < 14; ++c) {
        if (a == c) continue;
        const BridgePath p = find_bridge(g, a, c, 3);
        ASSERT_TRUE(p.found());
        EXPECT_NEAR(p.cost, brute_force(d, a, c), 1e-12);
        EXPECT_EQ(p.shapes.front(), a);
        EXPECT_EQ(p.shapes.back(), c);
        std::vector<std::size_t> sorted = p.shapes;
        std::sort(sorted.begin(), sorted.end());
        EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
        double sum = 0.0;
        for (std::size_t k = 0; k + 1 < p.shapes.size(); ++k) sum += d(p.shapes[k], p.shapes[k + 1]);
        EXPECT_NEAR(sum, p.cost, 1e-12);
      }
  }
}

TEST(BridgePaths, ZeroDistancesDoNotCreateLoops) {
  // 1 and 2 are duplicates (distance 0); a walk 0-1-2-1-3 costs the same as 0-1-3 and must not be returned.
  DistanceMatrix d(4);
  d.set_symmetric(0, 1, 1);
  d.set_symmetric(0, 2, 1);
  d.set_symmetric(0, 3, 5);
  d.set_symmetric(1, 2, 0);
  d.set_symmetric(1, 3, 1);
  d.set_symmetric(2, 3, 1);
  const BridgePath p = find_bridge(BridgeGraph(d, {.neighbours = 0}), 0, 3, 4);
  EXPECT_EQ(p.shapes, (std::vector<std::size_t>{0, 1, 3}));
}

TEST(BridgePaths, NeighbourListsAndMissingPairsLimitTheEdges) {
  DistanceMatrix d = testing::planar_distances({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {10, 0}});
  const BridgeGraph two(d, {.neighbours = 2});
  ASSERT_EQ(two.edges(4).size(), 2u);
  EXPECT_EQ(two.edges(4)[0], (BridgeEdge{3, 7.0}));
  EXPECT_EQ(two.edges(4)[1], (BridgeEdge{2, 8.0}));
  d.set_symmetric(0, 1, std::numeric_limits<double>::quiet_NaN());
  const BridgeGraph sparse(d, {.neighbours = 0});
  EXPECT_EQ(sparse.edges(0).size(), 3u);
  const BridgePath p = find_bridge(sparse, 0, 1, 3);
  EXPECT_EQ(p.shapes, (std::vector<std::size_t>{0, 2, 1}));
  DistanceMatrix lonely(3);
  lonely.set_symmetric(0, 1, 1.0);
  EXPECT_FALSE(find_bridge(BridgeGraph(lonely), 0, 1, 3).found());
  EXPECT_THROW((void)find_bridge(sparse, 0, 0, 3), InvalidInput);
  EXPECT_THROW((void)find_bridge(sparse, 0, 9, 3), InvalidInput);
  EXPECT_THROW((void)find_bridge(sparse, 0, 1, 1), InvalidInput);
}

}  // namespace
}  // namespace topomorph
