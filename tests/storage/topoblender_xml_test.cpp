// SPDX-License-Identifier: GPL-3.0-or-later
#include "storage/topoblender_xml.h"

#include <gtest/gtest.h>

#include "core/graph/validate.h"
#include "storage/correspondence_txt.h"
#include "storage/native_graph.h"
#include "storage/shape_io.h"
#include "tests/support/graph_builders.h"
#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

TEST(RealChairPair, SourceLoadsWithItsPartsContactsGroupsAndMeshes) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const StructureGraph g = storage::read_shape(dir / "Source" / "SimpleChair1.xml");
  EXPECT_EQ(g.name, "SimpleChair1");
  EXPECT_EQ(g.part_count(), 12u);
  EXPECT_EQ(g.contacts.size(), 16u);
  EXPECT_EQ(g.groups.size(), 3u);
  const Part& back = g.parts[g.part_id("Back")];
  ASSERT_FALSE(back.is_curve());
  EXPECT_EQ(back.sheet().count_u(), 4u);
  EXPECT_EQ(back.sheet().count_v(), 4u);
  // First and sixth point of the file, in u-major order: cp[0][0] and cp[1][1].
  EXPECT_EQ(back.sheet().control(0, 0), Vec3(0.24237, 0.172828, 0.867317));
  EXPECT_EQ(back.sheet().control(1, 1), Vec3(0.0833256, 0.18051, 0.949133));
  EXPECT_EQ(g.parts[g.part_id("BarLeft")].control_count(), 37u);
  for (const Part& p : g.parts) {
    ASSERT_TRUE(p.mesh.has_value()) << p.name;
    EXPECT_GT(p.mesh->faces.size(), 0u) << p.name;
    EXPECT_GT(p.surface_samples.size(), p.mesh->vertices.size()) << p.name;
  }
  EXPECT_EQ(g.parts[g.part_id("Seat")].mesh->vertices.size(), 98u);
  EXPECT_EQ(g.groups[GroupId(0)].kind, SymmetryKind::Reflection);
  EXPECT_EQ(g.groups[GroupId(1)].kind, SymmetryKind::Rotation);
  // Seat : LegBackRight, first coordinate pair (0.963979, 0) on the seat.
  const Contact& c = g.contacts[ContactId(1)];
  EXPECT_EQ(g.parts[c.a].name, "Seat");
  EXPECT_EQ(c.coords_a[0].u, 0.963979);
  EXPECT_EQ(c.kind, ContactKind::Point);
}

TEST(RealChairPair, TargetLoads) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const StructureGraph g = storage::read_shape(dir / "Target" / "shortChair01.xml");
  EXPECT_EQ(g.part_count(), 10u);
  EXPECT_EQ(g.contacts.size(), 12u);
  EXPECT_EQ(g.groups.size(), 3u);
  const Part& seat = g.parts[g.part_id("Seat")];
  EXPECT_EQ(seat.sheet().count_u(), 8u);
  // Three bars in a row are a translation group.
  EXPECT_EQ(g.groups[GroupId(0)].kind, SymmetryKind::Translation);
}

TEST(RealChairPair, CorrespondenceFileResolvesAgainstBothShapes) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const auto named = storage::read_correspondence_txt(dir / "correspondence.txt");
  ASSERT_EQ(named.size(), 8u);
  EXPECT_EQ(named[7].source, std::vector<std::string>{"Back"});
  EXPECT_EQ(named[7].target, (std::vector<std::string>{"BarTop", "BarMiddle", "BarBottom"}));
  const storage::ReadShapeOptions no_meshes{.load_meshes = false};
  const StructureGraph s = storage::read_shape(dir / "Source" / "SimpleChair1.xml", no_meshes);
  const StructureGraph t = storage::read_shape(dir / "Target" / "shortChair01.xml", no_meshes);
  const Correspondence c = resolve_names(named, s, t);
  EXPECT_EQ(c.pairs().size(), 10u);
  EXPECT_EQ(unmatched_source(c, s).size(), 4u);  // the four SeatBar parts shrink
  EXPECT_TRUE(unmatched_target(c, t).empty());
}

TEST(RealChairPair, XmlAndNativeRoundTripsAreExact) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const storage::ReadShapeOptions no_meshes{.load_meshes = false};
  for (const auto* file : {"Source/SimpleChair1.xml", "Target/shortChair01.xml"}) {
    const StructureGraph g = storage::read_shape(dir / file, no_meshes);
    const TempDir tmp;
    storage::write_shape(g, tmp / (g.name + ".xml"));
    storage::write_shape(g, tmp / (g.name + ".json"));
    EXPECT_EQ(storage::read_shape(tmp / (g.name + ".xml"), no_meshes), g) << file;
    EXPECT_EQ(storage::read_shape(tmp / (g.name + ".json"), no_meshes), g) << file;
  }
}

TEST(NativeGraph, RoundTripKeepsGeneratorsAndLineContacts) {
  StructureGraph g = simple_chair();
  g.contacts[ContactId(0)].kind = ContactKind::Line;
  g.contacts[ContactId(0)].coords_a = {{0.1, 0.2}, {0.3, 0.4}, {0.5, 0.6}};
  g.contacts[ContactId(0)].coords_b = {{0.9, 0}, {0.95, 0}, {1.0, 0}};
  const std::string text = storage::format_native_graph(g);
  EXPECT_EQ(storage::parse_native_graph(text, "mem.json"), g);
  const std::string xml = storage::format_topoblender_xml(g);
  StructureGraph back = storage::parse_topoblender_xml(xml, "mem.xml");
  back.name = g.name;
  detect_symmetries(back);
  EXPECT_EQ(back, g);
}

}  // namespace
}  // namespace topomorph
