// SPDX-License-Identifier: GPL-3.0-or-later
// Single-source bridge paths against the per-pair search they replace at scale.
#include "core/collection/bridges_from.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "core/common/errors.h"
#include "tests/core/collection/matrices.h"

namespace topomorph {
namespace {

TEST(BridgesFrom, EqualsFindBridgeForEveryTarget) {
  // Random distances have no ties, so the paths must be the very same; sparse neighbour lists and
  // missing pairs make many targets unreachable within the hops.
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
    for (std::size_t neighbours : {0, 3, 6})
      for (std::size_t hops : {2, 3, 4}) {
        DistanceMatrix d = testing::random_distances(17, seed);
        for (std::size_t k = 0; k < 12; ++k)
          if ((k * 5 + 3) % 17 != k) d.set_symmetric(k, (k * 5 + 3) % 17, std::numeric_limits<double>::quiet_NaN());
        const BridgeGraph g(d, {.neighbours = neighbours});
        for (std::size_t s = 0; s < 17; ++s) {
          const BridgesFrom all = find_bridges_from(g, s, hops);
          ASSERT_EQ(all.size(), 17u);
          EXPECT_FALSE(all.found(s));
          for (std::size_t t = 0; t < 17; ++t) {
            if (t == s) continue;
            const BridgePath one = find_bridge(g, s, t, hops);
            ASSERT_EQ(all.found(t), one.found()) << s << " → " << t;
            EXPECT_EQ(all.path(t), one) << s << " → " << t << ", " << neighbours << " neighbours, " << hops << " hops";
            EXPECT_EQ(all.hops(t), one.hops());
            if (one.found()) {
              EXPECT_EQ(all.cost(t), one.cost);
            }
          }
        }
      }
}

TEST(BridgesFrom, NeverUsesTheDirectEdgeOrTheTargetAsABridge) {
  // 0 → 3 directly costs 1, and 3 is the first shape of every cheap walk from 0: the cheapest walks of
  // 2 and 3 hops to 3 start with the direct edge (0-3-1-3 costs 1.2); the bridge must avoid it.
  DistanceMatrix d(4);
  d.set_symmetric(0, 1, 5);
  d.set_symmetric(0, 2, 6);
  d.set_symmetric(0, 3, 1);
  d.set_symmetric(1, 2, 4);
  d.set_symmetric(1, 3, 0.1);
  d.set_symmetric(2, 3, 0.2);
  const BridgesFrom all = find_bridges_from(BridgeGraph(d, {.neighbours = 0}), 0, 3);
  EXPECT_EQ(all.path(3).shapes, (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_DOUBLE_EQ(all.cost(3), 5.1);
  // To 1: 0-3-1 (1.1) is a bridge through 3; to 2: 0-3-2 (1.2).
  EXPECT_EQ(all.path(1).shapes, (std::vector<std::size_t>{0, 3, 1}));
  EXPECT_EQ(all.path(2).shapes, (std::vector<std::size_t>{0, 3, 2}));
}

TEST(BridgesFrom, ZeroDistancesGiveSimplePathsOfEqualCost) {
  // Duplicates 1 and 2 make walks with repeated shapes tie with simple ones.
  DistanceMatrix d(5);
  d.set_symmetric(0, 1, 1);
  d.set_symmetric(0, 2, 1);
  d.set_symmetric(0, 3, 5);
  d.set_symmetric(0, 4, 5);
  d.set_symmetric(1, 2, 0);
  d.set_symmetric(1, 3, 1);
  d.set_symmetric(2, 3, 1);
  d.set_symmetric(1, 4, 0);
  d.set_symmetric(2, 4, 0);
  d.set_symmetric(3, 4, 1);
  const BridgeGraph g(d, {.neighbours = 0});
  for (std::size_t s = 0; s < 5; ++s) {
    const BridgesFrom all = find_bridges_from(g, s, 4);
    for (std::size_t t = 0; t < 5; ++t) {
      if (t == s) continue;
      const BridgePath p = all.path(t);
      ASSERT_TRUE(p.found());
      EXPECT_EQ(p.cost, find_bridge(g, s, t, 4).cost);
      EXPECT_GE(p.hops(), 2u);
      std::vector<std::size_t> sorted = p.shapes;
      std::sort(sorted.begin(), sorted.end());
      EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << s << " → " << t;
    }
  }
}

TEST(BridgesFrom, RejectsBadArguments) {
  const BridgeGraph g(testing::random_distances(4, 1));
  EXPECT_THROW((void)find_bridges_from(g, 4, 3), InvalidInput);
  EXPECT_THROW((void)find_bridges_from(g, 0, 1), InvalidInput);
  EXPECT_THROW((void)find_bridges_from(g, 0, 256), InvalidInput);
}

}  // namespace
}  // namespace topomorph
