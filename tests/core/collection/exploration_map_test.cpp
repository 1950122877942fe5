// SPDX-License-Identifier: GPL-3.0-or-later
// The planar Delaunay triangulation (CGAL firewall) and the exploration map built on it.
#include "core/collection/exploration_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/errors.h"
#include "core/geometry/cgal/delaunay_2.h"
#include "tests/core/collection/matrices.h"

namespace topomorph {
namespace {

using Edges = std::vector<std::pair<std::size_t, std::size_t>>;

TEST(Delaunay, SquareWithCentreHasEightEdges) {
  const DelaunayEdges t = delaunay_edges({{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}});
  EXPECT_EQ(t.edges, (Edges{{0, 1}, {0, 3}, {0, 4}, {1, 2}, {1, 4}, {2, 3}, {2, 4}, {3, 4}}));
}

TEST(Delaunay, TriangulatesAJitteredGrid) {
  // A jittered 6 × 6 grid (point 6i + j near (i, j)). Euler's formula for a triangulation with h hull
  // points gives E = 3n − 3 − h edges; and every grid side is a Gabriel edge (no other point in the
  // circle on it as diameter), which every Delaunay triangulation contains.
  Rng rng(2);
  std::vector<Vec2> points;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) points.emplace_back(i + 0.1 * rng.uniform(), j + 0.1 * rng.uniform());
  const DelaunayEdges t = delaunay_edges(points);
  EXPECT_GE(t.edges.size(), 3u * 36 - 3 - 20);
  EXPECT_LE(t.edges.size(), 3u * 36 - 3 - 3);
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = 0; j < 6; ++j) {
      const std::size_t p = 6 * i + j;
      if (j + 1 < 6) {
        EXPECT_TRUE(std::binary_search(t.edges.begin(), t.edges.end(), std::pair{p, p + 1})) << p;
      }
      if (i + 1 < 6) {
        EXPECT_TRUE(std::binary_search(t.edges.begin(), t.edges.end(), std::pair{p, p + 6})) << p;
      }
    }
}

TEST(Delaunay, CollinearAndCoincidentPoints) {
  EXPECT_EQ(delaunay_edges({{0, 0}, {2, 0}, {1, 0}}).edges, (Edges{{0, 2}, {1, 2}}));
  const DelaunayEdges dup = delaunay_edges({{0, 0}, {1, 0}, {0, 1}, {1, 0}});
  EXPECT_EQ(dup.representative, (std::vector<std::size_t>{0, 1, 2, 1}));
  EXPECT_EQ(dup.edges, (Edges{{0, 1}, {0, 2}, {1, 2}}));
  EXPECT_TRUE(delaunay_edges({{1, 1}, {1, 1}}).edges.empty());
  EXPECT_TRUE(delaunay_edges({}).edges.empty());
  EXPECT_THROW((void)delaunay_edges({{0, 0}, {std::numeric_limits<double>::quiet_NaN(), 0}}), InvalidInput);
}

TEST(ExplorationMap, KeepsDelaunayEdgesOfSimilarShapes) {
  const DistanceMatrix d = testing::planar_distances({{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}});
  const ExplorationMap all = exploration_map(d);
  EXPECT_EQ(all.delaunay_edge_count, 8u);
  EXPECT_EQ(all.edges.size(), 8u);
  EXPECT_LT(all.stress, 1e-8);
  const ExplorationMap near = exploration_map(d, {.max_edge_distance = 1.5});
  ASSERT_EQ(near.edges.size(), 4u);  // only the spokes to the centre (√2 each); the sides are 2
  for (const MapEdge& e : near.edges) EXPECT_EQ(e.b, 4u);
  EXPECT_THROW((void)exploration_map(d, {.max_edge_distance = -1.0}), InvalidInput);
}

TEST(ExplorationMap, QuantileThresholdIsRelativeToTheTriangulation) {
  // Eight edges: four spokes of √2 and four sides of 2. The upper median (index 4 of 8) is a side, so
  // q = 0.5 keeps all; q = 0.4 (index 3) is a spoke, so only the spokes stay.
  const DistanceMatrix d = testing::planar_distances({{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}});
  const ExplorationMap median = exploration_map(d, {.max_edge_quantile = 0.5});
  EXPECT_EQ(median.edges.size(), 8u);
  EXPECT_NEAR(median.edge_threshold, 2.0, 1e-12);
  const ExplorationMap low = exploration_map(d, {.max_edge_quantile = 0.4});
  EXPECT_EQ(low.edges.size(), 4u);
  EXPECT_NEAR(low.edge_threshold, std::sqrt(2.0), 1e-12);
  // The absolute threshold still applies when it is the lower one.
  EXPECT_EQ(exploration_map(d, {.max_edge_distance = 1.0, .max_edge_quantile = 0.5}).edges.size(), 0u);
  EXPECT_EQ(exploration_map(d).edge_threshold, std::numeric_limits<double>::infinity());
  EXPECT_THROW((void)exploration_map(d, {.max_edge_quantile = 1.5}), InvalidInput);
}

}  // namespace
}  // namespace topomorph
