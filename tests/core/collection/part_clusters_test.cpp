// SPDX-License-Identifier: GPL-3.0-or-later
// The streamed co-analysis part graph, Markov clustering of it, and the Table 3.2 scores.
#include "core/collection/part_clusters.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/collection/part_class_scores.h"
#include "core/collection/part_graph.h"
#include "core/common/errors.h"
#include "core/common/rng.h"

namespace topomorph {
namespace {

std::vector<PartPair> pairs(std::initializer_list<std::pair<int, int>> items) {
  std::vector<PartPair> out;
  for (auto [s, t] : items) out.emplace_back(PartId(s), PartId(t));
  return out;
}

TEST(PartGraph, NumbersNodesShapeByShape) {
  PartGraphBuilder b({2, 0, 3});
  b.add_pair(0, 2, pairs({{0, 0}, {1, 2}}));
  const PartGraph g = b.build();
  EXPECT_EQ(g.node_count(), 5u);
  EXPECT_EQ(g.link_count(), 2u);
  EXPECT_EQ(g.node(2, PartId(1)), 3u);
  EXPECT_EQ(g.shape_of(3), 2u);
  EXPECT_EQ(g.part_of(4), PartId(2));
  EXPECT_EQ(g.shape_of(1), 0u);
}

TEST(PartGraph, SplitMatchesSpreadTheirWeight) {
  PartGraphBuilder b({1, 4});
  b.add_pair(0, 1, pairs({{0, 0}, {0, 1}, {0, 2}, {0, 3}}), 2.0);  // one leg onto four legs
  const PartGraph g = b.build();
  ASSERT_EQ(g.link_offsets[1] - g.link_offsets[0], 4u);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(g.weights[k], 2.0 / 2.0);  // weight / √(4 · 1)
}

TEST(PartGraph, KeepsOnlyTheStrongestLinksPerPartInBoundedMemory) {
  // Part 0 of shape 0 is matched to part 0 of shapes 1..9 with weights 0.1 .. 0.9; keep 3 per part.
  PartGraphBuilder b(std::vector<std::size_t>(10, 1), {.links_per_part = 3});
  for (std::size_t s = 1; s < 10; ++s) b.add_pair(0, s, pairs({{0, 0}}), 0.1 * static_cast<double>(s));
  EXPECT_EQ(b.links_streamed(), 9u);
  const PartGraph g = b.build();
  // Node 0 keeps shapes 7, 8, 9; every other node keeps its only link, so all 9 links survive.
  EXPECT_EQ(g.link_count(), 9u);
  PartGraphBuilder strict(std::vector<std::size_t>(4, 1), {.links_per_part = 1});
  strict.add_pair(0, 1, pairs({{0, 0}}), 0.5);
  strict.add_pair(0, 2, pairs({{0, 0}}), 0.9);
  strict.add_pair(1, 2, pairs({{0, 0}}), 0.7);
  strict.add_pair(0, 3, pairs({{0, 0}}), 0.1);  // weaker than what 0 keeps, and 3 keeps it
  const PartGraph s = strict.build();
  // 0 keeps 0-2 (0.9), 1 keeps 1-2 (0.7), 2 keeps 0-2, 3 keeps 0-3: links 0-2, 1-2, 0-3.
  EXPECT_EQ(s.link_count(), 3u);
  EXPECT_EQ(std::vector<std::uint32_t>(s.links.begin() + static_cast<std::ptrdiff_t>(s.link_offsets[0]),
                                       s.links.begin() + static_cast<std::ptrdiff_t>(s.link_offsets[1])),
            (std::vector<std::uint32_t>{2, 3}));
}

TEST(PartGraph, RejectsRepeatedPairsAndBadParts) {
  PartGraphBuilder b({2, 2, 2});
  b.add_pair(0, 1, pairs({{0, 0}}));
  EXPECT_THAT([&] { b.add_pair(1, 0, pairs({{0, 0}})); }, ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("(1, 0)")));
  EXPECT_THROW(b.add_pair(0, 0, {}), InvalidInput);
  EXPECT_THROW(b.add_pair(0, 3, {}), InvalidInput);
  EXPECT_THROW(b.add_pair(0, 2, pairs({{2, 0}})), InvalidInput);
  EXPECT_THROW(b.add_pair(0, 2, pairs({{0, 0}}), 0.0), InvalidInput);
  EXPECT_THROW(PartGraphBuilder({1}, {.links_per_part = 0}), InvalidInput);
}

TEST(MarkovClustering, SeparatesTwoCliquesJoinedByAWeakLink) {
  // Eight one-part shapes; 0..3 all linked, 4..7 all linked, one weak link 3-4.
  PartGraphBuilder b(std::vector<std::size_t>(8, 1));
  for (std::size_t i = 0; i < 8; ++i)
    for (std::size_t j = i + 1; j < 8; ++j) {
      if ((i < 4) == (j < 4))
        b.add_pair(i, j, pairs({{0, 0}}));
      else if (i == 3 && j == 4)
        b.add_pair(i, j, pairs({{0, 0}}), 0.05);
    }
  const PartClusters c = cluster_parts(b.build());
  EXPECT_TRUE(c.converged);
  EXPECT_EQ(c.count, 2u);
  EXPECT_EQ(c.cluster, (std::vector<std::size_t>{0, 0, 0, 0, 1, 1, 1, 1}));
}

TEST(MarkovClustering, IsolatedPartsAreClassesOfTheirOwn) {
  PartGraphBuilder b({2, 2});
  b.add_pair(0, 1, pairs({{0, 0}}));
  const PartClusters c = cluster_parts(b.build());
  EXPECT_EQ(c.count, 3u);
  EXPECT_EQ(c.cluster, (std::vector<std::size_t>{0, 1, 0, 2}));
}

// 30 shapes of 4 parts in 3 latent classes (part p of every shape is class p % 3, parts 2 and 3
// both class 2 — "two legs"); each pair's correspondence matches classes, with one wrong pair in
// five correspondences.
struct PlantedSet {
  std::vector<PartLabels> labels;
  std::vector<std::string> categories;
  PartGraph graph;
  PlantedSet() {
    const std::size_t n = 30;
    const char* names[4] = {"seat", "back", "leg.left", "leg.right"};
    for (std::size_t s = 0; s < n; ++s) {
      PartLabels l;
      for (const char* name : names) l.push_back(name);
      labels.push_back(l);
      categories.push_back("chair");
    }
    Rng rng(21);
    PartGraphBuilder b(std::vector<std::size_t>(n, 4), {.links_per_part = 16});
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        std::vector<PartPair> c = pairs({{0, 0}, {1, 1}, {2, 2}, {3, 3}});
        if (rng.chance(0.2)) c[1].second = PartId(2);  // back onto a leg
        b.add_pair(i, j, c, rng.uniform(0.5, 1.0));
      }
    graph = b.build();
  }
};

TEST(MarkovClustering, RecoversPlantedPartClassesFromANoisyStream) {
  const PlantedSet set;
  const PartClusters c = cluster_parts(set.graph);
  // Seats together, backs together, each leg side together (the correspondences never cross legs).
  for (std::size_t s = 1; s < 30; ++s)
    for (std::size_t p = 0; p < 4; ++p)
      EXPECT_EQ(c.cluster[set.graph.node(s, PartId(p))], c.cluster[set.graph.node(0, PartId(p))]);
  EXPECT_EQ(c.count, 4u);
  const EvaluationTable t = score_part_classes(set.graph, c.cluster, set.labels, set.categories);
  ASSERT_EQ(t.categories.size(), 1u);
  // Predicted: 4 pairs per shape pair, all with equal coarse labels; truth adds the two cross-leg pairs.
  EXPECT_DOUBLE_EQ(t.categories[0].coarse.precision, 1.0);
  EXPECT_NEAR(t.categories[0].coarse.recall, 4.0 / 6.0, 1e-12);
  EXPECT_EQ(t.categories[0].pairs, 30u * 29 / 2);
  EXPECT_EQ(cluster_parts(set.graph).cluster, c.cluster);
}

TEST(PartClassScores, OneClassForEverythingIsImpreciseAndRejectsBadSizes) {
  const PlantedSet set;
  const std::vector<std::size_t> one(set.graph.node_count(), 0);
  const EvaluationTable t = score_part_classes(set.graph, one, set.labels, set.categories);
  // Every part pairs with every part: 16 predicted, truth = seat, back, 4 leg pairs = 6.
  EXPECT_DOUBLE_EQ(t.categories[0].coarse.precision, 6.0 / 16.0);
  EXPECT_DOUBLE_EQ(t.categories[0].coarse.recall, 1.0);
  EXPECT_THROW((void)score_part_classes(set.graph, {0, 1}, set.labels, set.categories), InvalidInput);
  std::vector<PartLabels> short_labels = set.labels;
  short_labels[3].resize(2);
  EXPECT_THAT([&] { (void)score_part_classes(set.graph, one, short_labels, set.categories); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("shape 3")));
}

TEST(MarkovClustering, RejectsBadOptions) {
  const PartGraph g = PartGraphBuilder({1, 1}).build();
  EXPECT_THROW((void)cluster_parts(g, {.inflation = 1.0}), InvalidInput);
  EXPECT_THROW((void)cluster_parts(g, {.self_loop = -1.0}), InvalidInput);
  EXPECT_THROW((void)cluster_parts(g, {.prune_below = 1.0}), InvalidInput);
  EXPECT_THROW((void)cluster_parts(g, {.max_entries = 0}), InvalidInput);
}

}  // namespace
}  // namespace topomorph
