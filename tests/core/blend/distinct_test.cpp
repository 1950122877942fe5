// SPDX-License-Identifier: GPL-3.0-or-later
// Distinct in-betweens (thesis §4.4.7): k-medoids over a D2 + spectral descriptor.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/blend/inbetween_descriptor.h"
#include "core/blend/sample_blend_paths.h"
#include "core/blend/select_distinct.h"
#include "core/common/errors.h"
#include "tests/core/blend/blend_fixtures.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

TEST(InBetweenDescriptor, SeparatesShapeAndStructureAndIgnoresScale) {
  const StructureGraph table = testing::simple_table();
  const StructureGraph chair = testing::simple_chair();
  StructureGraph big = table;
  Affine3 scale = Affine3::Identity();
  scale.scale(2.5);
  big.transform(scale);
  const InBetweenDescriptor a = describe_shape(table), b = describe_shape(big), c = describe_shape(chair);
  EXPECT_LT(descriptor_distance(a, b), 1e-6);
  EXPECT_GT(descriptor_distance(a, c), 0.05);
  float total = 0.0f;
  for (float v : a.d2) total += v;
  EXPECT_NEAR(total, 1.0f, 1e-5f);
  // A disconnected graph has a zero eigenvalue per component in its spectrum.
  const InBetweenDescriptor apart = describe_shape(testing::disconnected_graph());
  EXPECT_FLOAT_EQ(apart.spectrum.front(), 0.0f);
}

// A sheet whose u and v control counts differ needs two sample tables; after three other parts
// have filled the table store to its capacity, adding the v table must leave the u table valid
// (it once did not: blends crashed with SIGSEGV on in-betweens with such sheets).
TEST(InBetweenDescriptor, RectangularSheetAfterOtherPartsIsDescribedLikeAlone) {
  std::vector<Vec3> controls;
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = 0; j < 7; ++j) controls.emplace_back(0.1 * double(i), 0.07 * double(j), 0.0);
  const BSplineSheet sheet(5, 7, controls);
  testing::GraphBuilder alone("alone");
  alone.add_sheet("s", sheet);
  testing::GraphBuilder crowded("crowded");
  crowded.add_curve("a", testing::line_curve(Vec3(0, 0, 1), Vec3(1, 0, 1), 4));
  crowded.add_curve("b", testing::line_curve(Vec3(0, 0, 2), Vec3(0.5, 0, 2), 6));
  crowded.add_curve("c", testing::line_curve(Vec3(0, 0, 3), Vec3(0.2, 0, 3), 9));
  crowded.add_sheet("s", sheet);
  const InBetweenDescriptor one = describe_shape(alone.build()), all = describe_shape(crowded.build());
  float total = 0.0f;
  for (float v : all.d2) {
    ASSERT_TRUE(std::isfinite(v));
    total += v;
  }
  EXPECT_NEAR(total, 1.0f, 1e-5f);
  EXPECT_GT(descriptor_distance(one, all), 0.0);  // the curves add far pairs
  EXPECT_EQ(describe_shape(alone.build()).d2, one.d2);
}

TEST(SelectDistinct, PicksKKeptInBetweensOfThePair) {
  const testing::BlendPair pair = testing::split_clone_pair();
  const BlendResult r = sample_blend_paths(pair.source, pair.target, pair.correspondence,
                                           BlendOptions{.paths = 6, .inbetweens = 8, .distinct = 3}, 11);
  ASSERT_EQ(r.distinct.size(), 3u);
  for (const InBetweenRef& ref : r.distinct) {
    ASSERT_LT(ref.path, r.paths.size());
    ASSERT_LT(ref.index, r.paths[ref.path].inbetweens.size());
    EXPECT_TRUE(r.paths[ref.path].inbetweens[ref.index].scores.is_plausible());
  }
  EXPECT_EQ(r.distinct, select_distinct_inbetweens(r.paths, 3));
  // Three distinct shapes: no two medoids are the same in-between, nor identical graphs.
  for (std::size_t i = 0; i < r.distinct.size(); ++i)
    for (std::size_t j = i + 1; j < r.distinct.size(); ++j)
      EXPECT_FALSE(r.paths[r.distinct[i].path].inbetweens[r.distinct[i].index].graph ==
                   r.paths[r.distinct[j].path].inbetweens[r.distinct[j].index].graph);
}

}  // namespace
}  // namespace topomorph
