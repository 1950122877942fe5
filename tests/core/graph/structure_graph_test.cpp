// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/graph/structure_graph.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/common/errors.h"
#include "core/graph/correspondence.h"
#include "core/graph/shape_summary.h"
#include "core/graph/validate.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

TEST(StructureGraph, NeighboursComponentsAndGroups) {
  const StructureGraph t = simple_table();
  EXPECT_EQ(t.part_count(), 5u);
  const PartId top = t.part_id("top");
  EXPECT_EQ(t.neighbours(top).size(), 4u);
  EXPECT_EQ(t.neighbours(t.part_id("leg_a")), std::vector<PartId>{top});
  EXPECT_EQ(t.contacts_of(top).size(), 4u);
  EXPECT_EQ(t.connected_components().size(), 1u);
  EXPECT_FALSE(t.group_of(top).has_value());
  EXPECT_EQ(t.group_of(t.part_id("leg_c")), GroupId(0));
  EXPECT_THROW((void)t.part_id("nope"), NotFound);
  const auto d = disconnected_graph().connected_components();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0], std::vector<PartId>{PartId(0)});
}

TEST(StructureGraph, HeightAndNormalization) {
  StructureGraph t = simple_table();
  EXPECT_NEAR(t.height(), 0.75, 1e-12);
  Affine3 m = Affine3::Identity();
  m.translate(Vec3(3, -2, 5));
  m.scale(4.0);
  t.transform(m);
  const StructureGraph n = normalized(t);
  EXPECT_NEAR(n.height(), 1.0, 1e-12);
  const Box3 box = n.bounding_box();
  EXPECT_NEAR(box.min().z(), 0.0, 1e-12);
  EXPECT_NEAR(box.center().x(), 0.0, 1e-12);
  EXPECT_NEAR(box.center().y(), 0.0, 1e-12);
  // A flat graph (zero height) normalizes by its largest extent instead of dividing by zero.
  GraphBuilder b("flat");
  b.add_sheet("s", flat_sheet({0, 0, 0}, {2, 0, 0}, {0, 1, 0}));
  const StructureGraph flat = normalized(b.build());
  EXPECT_TRUE(flat.bounding_box().sizes().allFinite());
  EXPECT_NEAR(flat.bounding_box().sizes().x(), 1.0, 1e-12);
}

TEST(DetectSymmetry, ReflectionRotationTranslation) {
  const StructureGraph chair = simple_chair();
  const SymmetryGroup& legs = chair.groups[GroupId(0)];
  EXPECT_EQ(legs.kind, SymmetryKind::Rotation);
  EXPECT_EQ(legs.generator.order, 4);
  EXPECT_GT(legs.generator.axis.z(), 0.999);
  EXPECT_LT((legs.generator.point.head<2>()).norm(), 1e-9);
  const SymmetryGroup& posts = chair.groups[GroupId(1)];
  EXPECT_EQ(posts.kind, SymmetryKind::Reflection);
  EXPECT_GT(std::abs(posts.generator.normal.x()), 0.999);
  EXPECT_NEAR(posts.generator.point.x(), 0.0, 1e-9);

  GraphBuilder b("slats");
  for (int i = 0; i < 4; ++i) b.add_curve("s" + std::to_string(i), line_curve({-0.2, 0, 0.5 + 0.1 * i}, {0.2, 0, 0.5 + 0.1 * i}));
  b.add_group({"s0", "s1", "s2", "s3"});
  const SymmetryGroup slats = b.build().groups[GroupId(0)];
  EXPECT_EQ(slats.kind, SymmetryKind::Translation);
  EXPECT_NEAR(std::abs(slats.generator.translation.z()), 0.1, 1e-9);
}

TEST(Validate, ValidGraphsHaveNoIssues) {
  EXPECT_TRUE(validate(simple_table()).empty());
  EXPECT_TRUE(validate(simple_chair()).empty());
  EXPECT_TRUE(validate(disconnected_graph()).empty());
}

bool mentions(const std::vector<ValidationIssue>& issues, const std::string& where, const std::string& what) {
  for (const auto& i : issues)
    if (i.where.find(where) != std::string::npos && i.message.find(what) != std::string::npos) return true;
  return false;
}

TEST(Validate, ReportsEveryProblemWithItsId) {
  StructureGraph g = simple_table();
  g.parts[PartId(1)].name = "top";                                                                            // duplicate id
  g.parts[PartId(2)].controls()[3] = Vec3(0, NAN, 0);                                                         // non-finite
  g.parts[PartId(3)].controls().clear();                                                                      // empty grid
  g.contacts[ContactId(0)].b = PartId(99);                                                                    // missing part
  g.contacts[ContactId(1)].coords_a[0].u = 1.5;                                                               // out of range
  g.groups.push_back(SymmetryGroup{.members = {PartId(4)}, .kind = SymmetryKind::Unknown, .generator = {}});  // one member
  g.groups.push_back(SymmetryGroup{.members = {PartId(4), PartId(42)}, .kind = SymmetryKind::Unknown, .generator = {}});
  const auto issues = validate(g);
  EXPECT_TRUE(mentions(issues, "part 1 'top'", "duplicates")) << issues.size();
  EXPECT_TRUE(mentions(issues, "part 2", "not finite"));
  EXPECT_TRUE(mentions(issues, "part 3", "empty control grid"));
  EXPECT_TRUE(mentions(issues, "contact 0", "missing part"));
  EXPECT_TRUE(mentions(issues, "contact 1", "outside [0,1]"));
  EXPECT_TRUE(mentions(issues, "group 1", "at least 2"));
  EXPECT_TRUE(mentions(issues, "group 2", "missing part"));
  EXPECT_TRUE(mentions(issues, "group 1", "already in group 0"));
  EXPECT_TRUE(mentions(validate(StructureGraph{}), "shape", "no parts"));
}

TEST(Validate, SheetGridMismatch) {
  StructureGraph g = simple_table();
  g.parts[PartId(0)].controls().pop_back();
  EXPECT_TRUE(mentions(validate(g), "part 0 'top'", "does not match"));
}

TEST(Correspondence, PairsAndUnmatchedAndNames) {
  const StructureGraph a = simple_chair(), b = simple_table();
  const Correspondence c = resolve_names({{{"seat"}, {"top"}}, {{"leg_fl", "leg_fr"}, {"leg_a"}}}, a, b);
  const auto pairs = c.pairs();
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0], std::make_pair(a.part_id("seat"), b.part_id("top")));
  EXPECT_EQ(unmatched_source(c, a).size(), a.part_count() - 3);
  EXPECT_EQ(unmatched_target(c, b).size(), 3u);
  EXPECT_THROW((void)resolve_names({{{"ghost"}, {"top"}}}, a, b), NotFound);
}

TEST(ShapeSummary, MeasuresPartsContactsAndGroups) {
  const ShapeSummary s = summarize(simple_table());
  EXPECT_EQ(s.parts.size(), 5u);
  EXPECT_EQ(s.sheet_count, 1u);
  EXPECT_NEAR(s.parts[0].extent, 1.2 * 0.8, 1e-9);
  EXPECT_NEAR(s.parts[1].extent, 0.75, 1e-9);
  EXPECT_EQ(s.parts[0].controls, "4x4");
  ASSERT_EQ(s.contacts.size(), 4u);
  EXPECT_LT(s.contacts[0].gap, 1e-9);  // legs touch the top exactly
  EXPECT_EQ(s.groups[0].kind, SymmetryKind::Rotation);
}

TEST(Correspondence, JoinSharedPartsGivesAPartition) {
  Correspondence c;
  c.matches.push_back({.source = {PartId(0)}, .target = {PartId(1)}, .origin = MatchOrigin::Coverage});
  c.matches.push_back({.source = {PartId(0)}, .target = {PartId(0)}});
  c.matches.push_back({.source = {PartId(2)},
                       .target = {PartId(2), PartId(3)},
                       .origin = MatchOrigin::Search,
                       .split = SplitForm::Cut,
                       .pieces = {1, 0}});
  c.matches.push_back({.source = {PartId(4)}, .target = {PartId(0)}, .origin = MatchOrigin::Coverage});
  const Correspondence j = join_shared_parts(c);
  ASSERT_EQ(j.matches.size(), 2u);
  // Matches 0, 1 and 3 share source part 0 or target part 0.
  EXPECT_EQ(j.matches[0].source, (std::vector<PartId>{PartId(0), PartId(4)}));
  EXPECT_EQ(j.matches[0].target, (std::vector<PartId>{PartId(0), PartId(1)}));
  EXPECT_EQ(j.matches[0].origin, MatchOrigin::Search);
  EXPECT_EQ(j.matches[0].split, SplitForm::None);
  // A lone Cut split is kept as it is.
  EXPECT_EQ(j.matches[1], c.matches[2]);
  // The joined 2 → 2 match implies every pair of its sides, one more than the pieces named.
  const auto joined = j.pairs(), original = c.pairs();
  EXPECT_TRUE(std::includes(joined.begin(), joined.end(), original.begin(), original.end()));
  EXPECT_EQ(joined.size(), original.size() + 1);
}

}  // namespace
}  // namespace topomorph
