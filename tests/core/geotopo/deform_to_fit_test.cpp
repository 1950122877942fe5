// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/geotopo/deform_to_fit.h and the propagation it drives.
#include "core/geotopo/deform_to_fit.h"

#include <gtest/gtest.h>

#include "core/geotopo/beam_search.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::flat_sheet;
using testing::GraphBuilder;
using testing::line_curve;

TEST(DeformToFit, CurveTakesTheTargetCurveWithEndsMatched) {
  GraphBuilder a("a"), b("b");
  a.add_curve("c", line_curve({0, 0, 0}, {0, 0, 1}, 9));
  b.add_curve("c", line_curve({0.2, 0, 1}, {0.1, 0, 0}, 5));  // reversed direction, shifted
  const ShapeSamples s(a.build(), {.normalize = false}), t(b.build(), {.normalize = false});
  DeformedShape state(s);
  apply_assignment(s, t, {SearchGroupId(0u), SearchGroupId(0u)}, state, true);
  const auto c = state.controls(0, 9);
  // The source's bottom end stays the bottom end: the target was reversed before resampling.
  EXPECT_NEAR((c.front() - Vec3(0.1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c.back() - Vec3(0.2, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_EQ(state.instance(0).target, PartId(0u));
  EXPECT_TRUE(state.is_fixed(PartId(0u)));
}

TEST(DeformToFit, SheetTakesTheTargetSheetCorners) {
  GraphBuilder a("a"), b("b");
  a.add_sheet("s", flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 4));
  b.add_sheet("s", flat_sheet({0.5, 0.5, 0.2}, {0, 0.5, 0}, {-0.8, 0, 0}, 6));  // rotated 90°, other grid
  const ShapeSamples s(a.build(), {.normalize = false}), t(b.build(), {.normalize = false});
  DeformedShape state(s);
  apply_assignment(s, t, {SearchGroupId(0u), SearchGroupId(0u)}, state, true);
  const auto c = state.controls(0, 16);
  const Box3 box = bounding_box(std::vector<Vec3>(c.begin(), c.end()));
  EXPECT_NEAR(box.min().x(), -0.3, 1e-12);
  EXPECT_NEAR(box.max().x(), 0.5, 1e-12);
  EXPECT_NEAR(box.min().y(), 0.5, 1e-12);
  EXPECT_NEAR(box.max().y(), 1.0, 1e-12);
  for (const Vec3& p : c) EXPECT_NEAR(p.z(), 0.2, 1e-12);
}

TEST(DeformToFit, CurveOntoSheetLiesOnItsMiddleIsoLine) {
  GraphBuilder a("a"), b("b");
  a.add_curve("c", line_curve({0, 0, 0}, {1, 0, 0}, 6));
  b.add_sheet("s", flat_sheet({0, 0, 0}, {2, 0, 0}, {0, 0.5, 0}, 4));
  const ShapeSamples s(a.build(), {.normalize = false}), t(b.build(), {.normalize = false});
  DeformedShape state(s);
  apply_assignment(s, t, {SearchGroupId(0u), SearchGroupId(0u)}, state, true);
  for (const Vec3& p : state.controls(0, 6)) EXPECT_NEAR(p.y(), 0.25, 1e-12);
  EXPECT_NEAR(state.controls(0, 6).back().x(), 2.0, 1e-12);
}

TEST(DeformToFit, SheetOntoCurveCollapses) {
  GraphBuilder a("a"), b("b");
  a.add_sheet("s", flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 0.3, 0}, 4));
  b.add_curve("c", line_curve({0, 1, 0}, {1, 1, 0}, 8));
  const ShapeSamples s(a.build(), {.normalize = false}), t(b.build(), {.normalize = false});
  DeformedShape state(s);
  apply_assignment(s, t, {SearchGroupId(0u), SearchGroupId(0u)}, state, true);
  for (const Vec3& p : state.controls(0, 16)) EXPECT_NEAR(p.y(), 1.0, 1e-12);
}

StructureGraph three_slats() {
  GraphBuilder b("slats");
  b.add_curve("s0", line_curve({0, 0, 0.2}, {1, 0, 0.2}));
  b.add_curve("s1", line_curve({0, 0, 0.5}, {1, 0, 0.5}));
  b.add_curve("s2", line_curve({0, 0, 0.8}, {1, 0, 0.8}));
  b.add_group({"s0", "s1", "s2"});
  return b.build();
}

TEST(DeformToFit, OneCurveSplitsIntoClonesOrEqualPieces) {
  GraphBuilder a("a");
  a.add_curve("post", line_curve({0.5, 0, 0}, {0.5, 0, 1}));
  const ShapeSamples s(a.build(), {.normalize = false}), t(three_slats(), {.normalize = false});
  ASSERT_EQ(t.groups().size(), 1u);
  for (SplitMode mode : {SplitMode::Clone, SplitMode::EqualLengthCut}) {
    DeformedShape state(s);
    apply_assignment(s, t, {SearchGroupId(0u), SearchGroupId(0u), mode}, state, true);
    EXPECT_EQ(state.copies(PartId(0u)), 3u);
    std::vector<PartId> targets;
    for (std::uint32_t i = 0; i != PartInstance::kNone; i = state.instance(i).next) {
      targets.push_back(state.instance(i).target);
      EXPECT_EQ(state.instance(i).piece_count, mode == SplitMode::Clone ? 1 : 3);
    }
    std::sort(targets.begin(), targets.end());
    EXPECT_EQ(targets, (std::vector<PartId>{PartId(0u), PartId(1u), PartId(2u)}));
  }
  EXPECT_TRUE(can_cut(s, t, SearchGroupId(0u), SearchGroupId(0u), 6));
}

TEST(DeformToFit, CurvesMergeOntoSheetStrips) {
  GraphBuilder b("back");
  b.add_sheet("back", flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 4));
  const ShapeSamples s(three_slats(), {.normalize = false}), t(b.build(), {.normalize = false});
  DeformedShape state(s);
  apply_assignment(s, t, {SearchGroupId(0u), SearchGroupId(0u)}, state, true);
  // Slats at z = 0.2, 0.5, 0.8 take the strips at 1/6, 1/2, 5/6 of the sheet, in order.
  const double want[3] = {1.0 / 6.0, 0.5, 5.0 / 6.0};
  for (std::uint32_t i = 0; i < 3; ++i)
    for (const Vec3& p : state.controls(i, 8)) EXPECT_NEAR(p.z(), want[i], 1e-9);
}

TEST(DeformToFit, ManyToManyResolvesByProximity) {
  const ShapeSamples chair(testing::simple_chair()), table(testing::simple_table());
  const SearchGroupId legs = chair.group_of(chair.graph().part_id("leg_fl"));
  const SearchGroupId posts = chair.group_of(chair.graph().part_id("post_l"));
  const auto same = resolve_part_targets(chair.groups()[legs], chair.groups()[legs]);
  for (std::size_t i = 0; i < same.size(); ++i) EXPECT_EQ(same[i], (std::vector<PartId>{chair.groups()[legs].members[i]}));
  // Two posts onto four legs: each post takes the two legs on its side (a 1 → 2 split each).
  const auto split = resolve_part_targets(chair.groups()[posts], chair.groups()[legs]);
  ASSERT_EQ(split.size(), 2u);
  EXPECT_EQ(split[0].size() + split[1].size(), 4u);
  (void)table;
}

}  // namespace
}  // namespace topomorph
