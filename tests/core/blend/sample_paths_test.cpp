// SPDX-License-Identifier: GPL-3.0-or-later
// Paths (thesis §4.4.5): seeded, independent of one another, filtered and ranked.
#include <gtest/gtest.h>

#include "core/blend/sample_blend_paths.h"
#include "core/geotopo/correspond.h"
#include "core/graph/validate.h"
#include "core/synthetic/collection.h"
#include "tests/core/blend/blend_fixtures.h"

namespace topomorph {
namespace {

struct ChairPair {
  StructureGraph source, target;
  Correspondence correspondence;
};

ChairPair benchmark_pair() {
  CollectionSpec spec;
  spec.count = 2;
  spec.categories = {Category::Chair};
  const auto shapes = generate_collection(spec);
  const GeoTopoResult r = correspond(shapes[0].shape.graph, shapes[1].shape.graph);
  return {shapes[0].shape.graph, shapes[1].shape.graph, r.correspondence};
}

TEST(SampleBlendPaths, TheSameSeedGivesTheSameResult) {
  const ChairPair p = benchmark_pair();
  const BlendOptions options{.paths = 5, .inbetweens = 9, .distinct = 2};
  const BlendResult a = sample_blend_paths(p.source, p.target, p.correspondence, options, 2026);
  const BlendResult b = sample_blend_paths(p.source, p.target, p.correspondence, options, 2026);
  ASSERT_EQ(a.paths.size(), b.paths.size());
  for (std::size_t i = 0; i < a.paths.size(); ++i) {
    EXPECT_EQ(a.paths[i].order, b.paths[i].order);
    EXPECT_EQ(a.paths[i].seed, b.paths[i].seed);
    ASSERT_EQ(a.paths[i].inbetweens.size(), b.paths[i].inbetweens.size());
    for (std::size_t j = 0; j < a.paths[i].inbetweens.size(); ++j) {
      EXPECT_EQ(a.paths[i].inbetweens[j].graph, b.paths[i].inbetweens[j].graph);
      EXPECT_EQ(a.paths[i].inbetweens[j].scores, b.paths[i].inbetweens[j].scores);
    }
  }
  EXPECT_EQ(a.ranking, b.ranking);
  EXPECT_EQ(a.distinct, b.distinct);
}

TEST(SampleBlendPaths, APathDoesNotDependOnWhichOtherPathsAreComputed) {
  const ChairPair p = benchmark_pair();
  const BlendOptions options{.paths = 6, .inbetweens = 7, .distinct = 0};
  const BlendResult all = sample_blend_paths(p.source, p.target, p.correspondence, options, 77);
  for (std::size_t path : {0u, 3u, 5u}) {
    const BlendPath alone = blend_path(*all.plan, path, path_seed(77, path), options);
    EXPECT_EQ(alone.order, all.paths[path].order);
    ASSERT_EQ(alone.inbetweens.size(), all.paths[path].inbetweens.size());
    for (std::size_t j = 0; j < alone.inbetweens.size(); ++j)
      EXPECT_EQ(alone.inbetweens[j].graph, all.paths[path].inbetweens[j].graph);
  }
  // Another seed gives other random orders (paths ≥ 2), the same default and reversed ones.
  const BlendResult other = sample_blend_paths(all.plan, options, 78);
  EXPECT_EQ(other.paths[0].order, all.paths[0].order);
  EXPECT_EQ(other.paths[1].order, all.paths[1].order);
  bool differs = false;
  for (std::size_t i = 2; i < options.paths; ++i) differs = differs || other.paths[i].order != all.paths[i].order;
  EXPECT_TRUE(differs);
}

TEST(SampleBlendPaths, FiltersRanksAndKeepsValidInBetweens) {
  const ChairPair p = benchmark_pair();
  BlendOptions options{.paths = 6, .inbetweens = 30, .distinct = 0};
  options.keep_rejected = true;
  const BlendResult r = sample_blend_paths(p.source, p.target, p.correspondence, options, 5);
  for (const BlendPath& path : r.paths) {
    EXPECT_EQ(path.sampled, 30u);  // b* may exceed the op count
    EXPECT_EQ(path.inbetweens.size(), 30u);
    std::size_t kept = 0;
    double previous = 0.0;
    for (const InBetween& ib : path.inbetweens) {
      EXPECT_TRUE(validate(ib.graph).empty());
      EXPECT_GT(ib.t, previous);
      EXPECT_LT(ib.t, 1.0);
      previous = ib.t;
      kept += ib.scores.is_plausible() ? 1 : 0;
    }
    EXPECT_EQ(kept, path.kept);
    EXPECT_GE(path.score, 0.0);
    EXPECT_LE(path.score, 1.0);
  }
  for (std::size_t i = 1; i < r.ranking.size(); ++i) EXPECT_GE(r.paths[r.ranking[i - 1]].score, r.paths[r.ranking[i]].score);
  // Without keep_rejected only the plausible ones remain.
  options.keep_rejected = false;
  const BlendPath filtered = blend_path(*r.plan, 3, path_seed(5, 3), options);
  EXPECT_EQ(filtered.inbetweens.size(), r.paths[3].kept);
  for (const InBetween& ib : filtered.inbetweens) EXPECT_TRUE(ib.scores.is_plausible());
}

}  // namespace
}  // namespace topomorph
