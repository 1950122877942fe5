// SPDX-License-Identifier: GPL-3.0-or-later
// Average-linkage shape clusters (nearest-neighbour chain) against naive agglomeration, and the cuts.
#include "core/collection/shape_clusters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "core/common/errors.h"
#include "tests/core/collection/matrices.h"

namespace topomorph {
namespace {

// Naive UPGMA: repeatedly merge the two clusters of smallest mean pairwise distance; merge heights.
std::vector<double> naive_heights(const DistanceMatrix& d) {
  std::vector<std::vector<std::size_t>> clusters;
  for (std::size_t i = 0; i < d.size(); ++i) clusters.push_back({i});
  std::vector<double> heights;
  while (clusters.size() > 1) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t ba = 0, bb = 0;
    for (std::size_t a = 0; a < clusters.size(); ++a)
      for (std::size_t b = a + 1; b < clusters.size(); ++b) {
        double sum = 0.0;
        for (std::size_t i : clusters[a])
          for (std::size_t j : clusters[b]) sum += d(i, j);
        const double mean = sum / static_cast<double>(clusters[a].size() * clusters[b].size());
        if (mean < best) {
          best = mean;
          ba = a;
          bb = b;
        }
      }
    heights.push_back(best);
    clusters[ba].insert(clusters[ba].end(), clusters[bb].begin(), clusters[bb].end());
    clusters.erase(clusters.begin() + static_cast<std::ptrdiff_t>(bb));
  }
  return heights;
}

TEST(ShapeClusters, DendrogramMatchesNaiveAverageLinkage) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const DistanceMatrix d = testing::random_distances(30, seed);
    const ShapeClusters c = cluster_shapes(d, {.cut = ClusterCut::Count, .count = 1});
    const std::vector<double> expected = naive_heights(d);
    ASSERT_EQ(c.dendrogram.size(), expected.size());
    for (std::size_t t = 0; t < expected.size(); ++t) EXPECT_NEAR(c.dendrogram[t].height, expected[t], 1e-12) << "merge " << t;
    EXPECT_EQ(c.dendrogram.back().size, 30u);
    for (std::size_t t = 0; t < c.dendrogram.size(); ++t) {
      EXPECT_LT(c.dendrogram[t].a, c.dendrogram[t].b);
      EXPECT_LT(c.dendrogram[t].b, 30 + t);  // children exist before their parent
    }
  }
}

TEST(ShapeClusters, SilhouetteCutFindsPlantedClusters) {
  const DistanceMatrix d = testing::planar_distances(testing::clustered_points(5, 7, 4));
  const ShapeClusters c = cluster_shapes(d);
  EXPECT_EQ(c.count, 5u);
  for (std::size_t i = 0; i < 35; ++i) EXPECT_EQ(c.cluster[i], i / 7);
  EXPECT_GT(c.silhouette, 0.7);
  ASSERT_EQ(c.silhouette_by_count.size(), 19u);
  for (const auto& [k, s] : c.silhouette_by_count) EXPECT_LE(s, c.silhouette) << k;
  EXPECT_DOUBLE_EQ(mean_silhouette(d, c.cluster), c.silhouette);
}

TEST(ShapeClusters, CountAndHeightCuts) {
  const DistanceMatrix d = testing::planar_distances({{0, 0}, {1, 0}, {10, 0}, {11, 0}, {30, 0}});
  const ShapeClusters three = cluster_shapes(d, {.cut = ClusterCut::Count, .count = 3});
  EXPECT_EQ(three.cluster, (std::vector<std::size_t>{0, 0, 1, 1, 2}));
  const ShapeClusters by_height = cluster_shapes(d, {.cut = ClusterCut::Height, .height = 1.0});
  EXPECT_EQ(by_height.cluster, three.cluster);
  EXPECT_EQ(cluster_shapes(d, {.cut = ClusterCut::Height, .height = 0.5}).count, 5u);
  EXPECT_EQ(cluster_shapes(d, {.cut = ClusterCut::Count, .count = 1}).cluster, std::vector<std::size_t>(5, 0));
}

TEST(ShapeClusters, MeanSilhouetteByHand) {
  // a, b at 0 and 1; c at 4. Clusters {a, b}, {c}: s(a) = (4 − 1) / 4, s(b) = (3 − 1) / 3, s(c) = 0.
  const DistanceMatrix d = testing::planar_distances({{0, 0}, {1, 0}, {4, 0}});
  EXPECT_DOUBLE_EQ(mean_silhouette(d, {0, 0, 1}), (0.75 + 2.0 / 3.0) / 3.0);
  EXPECT_DOUBLE_EQ(mean_silhouette(d, {0, 1, 2}), 0.0);
  EXPECT_THROW((void)mean_silhouette(d, {0, 2, 2}), InvalidInput);
}

TEST(ShapeClusters, RejectsBadOptionsAndAsymmetricInput) {
  const DistanceMatrix d = testing::random_distances(5, 2);
  EXPECT_THROW((void)cluster_shapes(d, {.cut = ClusterCut::Count, .count = 0}), InvalidInput);
  EXPECT_THROW((void)cluster_shapes(d, {.cut = ClusterCut::Count, .count = 6}), InvalidInput);
  EXPECT_THROW((void)cluster_shapes(d, {.cut = ClusterCut::Height, .height = -1.0}), InvalidInput);
  EXPECT_THROW((void)cluster_shapes(testing::random_distances(2, 2)), InvalidInput);  // silhouette needs 3
  DistanceMatrix directed = d;
  directed.set(1, 0, 0.001);
  EXPECT_THROW((void)cluster_shapes(directed), InvalidInput);
}

}  // namespace
}  // namespace topomorph
