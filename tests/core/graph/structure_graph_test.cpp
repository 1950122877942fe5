// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/graph/structure_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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
  EXPECT_TRUE(validate(single_part_graph()).empty());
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

TEST(Validate, SeveralPartsWithoutAnyContactAreInvalid) {
  // Issue 14: such a graph used to validate and then matched an intact graph at energy 0.
  EXPECT_TRUE(mentions(validate(disconnected_graph()), "shape 'disconnected'", "no contacts"));
  // A graph with contacts may still have several components (a floating part).
  StructureGraph g = simple_chair();
  Part floating = g.parts[PartId(0)];
  floating.name = "floating";
  floating.transform(Affine3(Eigen::Translation3d(5, 0, 0)));
  g.parts.push_back(std::move(floating));
  EXPECT_TRUE(validate(g).empty());
  EXPECT_GT(g.connected_components().size(), 1u);
}

TEST(Validate, CoordinatesAreBoundedSoNothingDerivedOverflows) {
  StructureGraph g = simple_chair();
  g.parts[PartId(1)].controls()[0] = Vec3(1e300, 0, 0);
  EXPECT_TRUE(mentions(validate(g), "part 1", "control point 0 [1e+300, 0, 0] exceeds the coordinate bound"));
  g = simple_chair();
  g.parts[PartId(0)].controls()[0].z() = -kMaxCoordinate;  // the bound itself is allowed
  EXPECT_TRUE(validate(g).empty());
  g.parts[PartId(0)].controls()[0].z() = -std::nextafter(kMaxCoordinate, 2 * kMaxCoordinate);
  EXPECT_TRUE(mentions(validate(g), "part 0", "coordinate bound"));
  g = simple_chair();
  g.parts[PartId(0)].mesh = TriangleMesh{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1e300, 0)}, {{0, 1, 2}}};
  g.parts[PartId(0)].mesh_path = "m.obj";
  EXPECT_TRUE(mentions(validate(g), "part 0", "mesh 'm.obj' vertex 2 [0, 1e+300, 0] exceeds"));
}

TEST(Validate, CoincidentControlPointsAndEmptyMeshesAreInvalid) {
  StructureGraph g = simple_chair();
  for (Part& p : g.parts)
    for (Vec3& c : p.controls()) c = Vec3::Zero();
  const auto issues = validate(g);
  EXPECT_TRUE(mentions(issues, "shape", "every control point lies at [0, 0, 0]"));
  EXPECT_TRUE(mentions(issues, "part 0", "coincide"));
  g = simple_chair();
  for (Vec3& c : g.parts[PartId(2)].controls()) c = Vec3(0.1, 0.2, 0.3);
  EXPECT_TRUE(mentions(validate(g), "part 2", "coincide at [0.1, 0.2, 0.3]"));
  g = simple_chair();
  g.parts[PartId(0)].mesh = TriangleMesh{};
  g.parts[PartId(0)].mesh_path = "empty.obj";
  EXPECT_TRUE(mentions(validate(g), "part 0", "mesh 'empty.obj' has 0 vertices and 0 faces"));
  g.parts[PartId(0)].mesh = TriangleMesh{{Vec3(0, 0, 0)}, {}};
  EXPECT_TRUE(mentions(validate(g), "part 0", "1 vertices and 0 faces"));
}

TEST(Validate, GeneratorsOfTheGroupsKindMustBeWellFormed) {
  const StructureGraph base = simple_chair();
  ASSERT_FALSE(base.groups.empty());
  const auto with = [&](SymmetryKind kind, auto edit) {
    StructureGraph g = base;
    SymmetryGroup& group = g.groups[GroupId(0)];
    group.kind = kind;
    group.generator = SymmetryGenerator{
        .point = Vec3::Zero(), .normal = Vec3::UnitX(), .axis = Vec3::UnitZ(), .order = 2, .translation = Vec3::UnitY()};
    edit(group.generator);
    return validate(g);
  };
  const auto none = [](SymmetryGenerator&) {};
  for (SymmetryKind kind : {SymmetryKind::Reflection, SymmetryKind::Rotation, SymmetryKind::Translation})
    EXPECT_TRUE(with(kind, none).empty()) << to_string(kind);
  EXPECT_TRUE(mentions(with(SymmetryKind::Reflection, [](auto& gen) { gen.normal = Vec3::Zero(); }), "group 0 (reflection)",
                       "generator normal [0, 0, 0] is not a unit vector"));
  EXPECT_TRUE(mentions(with(SymmetryKind::Reflection, [](auto& gen) { gen.normal = Vec3(0, 0, 3); }), "group 0", "length 3"));
  EXPECT_TRUE(with(SymmetryKind::Reflection, [](auto& gen) { gen.normal = Vec3(0.7071, 0.7071, 0); }).empty());
  EXPECT_TRUE(
      mentions(with(SymmetryKind::Rotation, [](auto& gen) { gen.order = 0; }), "group 0 (rotation)", "generator order 0"));
  EXPECT_TRUE(mentions(with(SymmetryKind::Rotation, [](auto& gen) { gen.axis = Vec3(0, 0, NAN); }), "group 0", "axis"));
  EXPECT_TRUE(mentions(with(SymmetryKind::Translation, [](auto& gen) { gen.translation = Vec3::Zero(); }), "group 0",
                       "translation [0, 0, 0]"));
  EXPECT_TRUE(mentions(with(SymmetryKind::Translation, [](auto& gen) { gen.translation = Vec3(0, 0, 1e300); }), "group 0",
                       "coordinate bound"));
  EXPECT_TRUE(
      mentions(with(SymmetryKind::Reflection, [](auto& gen) { gen.point = Vec3(1e7, 0, 0); }), "group 0", "generator point"));
  // The fields a kind does not use are not judged; Unknown reads none.
  EXPECT_TRUE(with(SymmetryKind::Reflection, [](auto& gen) { gen.order = 0; }).empty());
  EXPECT_TRUE(with(SymmetryKind::Unknown, [](auto& gen) { gen.normal = Vec3::Zero(); }).empty());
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
