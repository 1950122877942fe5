// SPDX-License-Identifier: GPL-3.0-or-later
// The bad-input corpus (tests/storage/malformed): every file gets a typed error whose message names
// the file and the element, field or id at fault — never a crash, never a silent wrong graph.
#include <gtest/gtest.h>

#include <fstream>

#include "core/common/errors.h"
#include "storage/correspondence_txt.h"
#include "storage/obj_io.h"
#include "storage/shape_collection.h"
#include "storage/shape_io.h"
#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

enum class Expect { Format, Missing };

struct Case {
  const char* file;
  Expect error;
  std::vector<const char*> mentions;  // besides the file name
};

std::filesystem::path corpus() { return source_dir() / "tests" / "storage" / "malformed"; }

class MalformedShape : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedShape, GetsATypedErrorNamingTheFileAndTheElement) {
  const Case& c = GetParam();
  const std::filesystem::path path = corpus() / c.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  std::string message;
  bool right_type = false;
  try {
    (void)storage::read_shape(path);
    FAIL() << c.file << " was accepted";
  } catch (const MissingInput& e) {
    right_type = c.error == Expect::Missing;
    message = e.what();
  } catch (const FormatError& e) {
    right_type = c.error == Expect::Format;
    message = e.what();
  }
  EXPECT_TRUE(right_type) << c.file << ": " << message;
  EXPECT_NE(message.find(c.file), std::string::npos) << message;
  for (const char* m : c.mentions)
    EXPECT_NE(message.find(m), std::string::npos) << c.file << ": '" << m << "' not in: " << message;
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, MalformedShape,
    ::testing::Values(
        Case{"truncated.xml", Expect::Format, {"not well-formed"}},
        Case{"missing_controls.xml", Expect::Format, {"node 'a'", "<controls>"}},
        Case{"wrong_point_count.xml", Expect::Format, {"node 'a'", "promise 3 points, found 2"}},
        Case{"nan_point.xml", Expect::Format, {"node 'a'", "<point> 0", "not finite"}},
        Case{"inf_point.xml", Expect::Format, {"node 'a'", "not finite"}},
        Case{"unknown_node_in_edge.xml", Expect::Format, {"edge 'a : ghost'", "unknown node 'ghost'"}},
        Case{"unknown_node_in_group.xml", Expect::Format, {"group 0", "unknown node 'phantom'"}},
        Case{"empty.xml", Expect::Format, {"empty file"}}, Case{"whitespace_only.xml", Expect::Format, {"empty file"}},
        Case{"no_document_root.xml", Expect::Format, {"<document>"}},
        Case{"bad_type.xml", Expect::Format, {"node 'a'", "'TUBE'"}},
        Case{"point_with_two_numbers.xml", Expect::Format, {"node 'a'", "has 2 numbers, needs 3"}},
        Case{"non_numeric_point.xml", Expect::Format, {"node 'a'", "'zero', not a number"}},
        Case{"sheet_one_count.xml", Expect::Format, {"node 's'", "two <c> counts"}},
        Case{"duplicate_node.xml", Expect::Format, {"node 'a' is defined twice"}},
        Case{"edge_one_end.xml", Expect::Format, {"edge 'a : b'", "exactly two <n>"}},
        Case{"edge_missing_coord.xml", Expect::Format, {"edge 'a : b'", "two <coord>"}},
        Case{"weights_mismatch.xml", Expect::Format, {"node 'a'", "3 <weights> for 2 points"}},
        Case{"group_one_member.xml", Expect::Format, {"group 0", "at least 2"}},
        Case{"edge_coordinate_out_of_range.xml", Expect::Format, {"contact 0 'a : b'", "outside [0,1]"}},
        Case{"missing_mesh.xml", Expect::Missing, {"node 'a'", "does_not_exist.obj"}},
        Case{"bad_mesh.xml", Expect::Format, {"node 'a'", "bad_face.obj", ":4:", "face index 7"}},
        Case{"bad_version.json", Expect::Format, {"version", "unsupported"}},
        Case{"missing_points.json", Expect::Format, {"parts[0]", "missing field 'points'"}},
        Case{"unknown_part_in_contact.json", Expect::Format, {"contacts[0].parts[1]", "unknown part 'zz'"}},
        Case{"overflow_point.json", Expect::Format, {"not valid JSON", "overflow"}},
        Case{"truncated.json", Expect::Format, {"not valid JSON"}},
        // Issue 14: inputs that used to be accepted.
        Case{"huge_point.xml", Expect::Format, {"part 0 'a'", "control point 1", "coordinate bound"}},
        Case{"huge_point.json", Expect::Format, {"part 1 'b'", "control point 1", "coordinate bound"}},
        Case{"coincident_points.xml",
             Expect::Format,
             {"shape 'coincident_points'", "every control point", "part 0 'a'", "coincide"}},
        Case{"collapsed_part.xml", Expect::Format, {"part 0 'a'", "coincide", "needs extent"}},
        Case{"no_contacts.xml", Expect::Format, {"shape 'no_contacts'", "no contacts"}},
        Case{
            "reflection_zero_normal.json", Expect::Format, {"group 0 (reflection)", "generator normal [0, 0, 0]", "unit vector"}},
        Case{"reflection_long_normal.json", Expect::Format, {"group 0 (reflection)", "generator normal", "length 2"}},
        Case{"rotation_order_zero.json", Expect::Format, {"group 0 (rotation)", "generator order 0"}},
        Case{"rotation_zero_axis.json", Expect::Format, {"group 0 (rotation)", "generator axis [0, 0, 0]"}},
        Case{"translation_zero_step.json", Expect::Format, {"group 0 (translation)", "generator translation [0, 0, 0]"}},
        Case{"generator_point_huge.json", Expect::Format, {"group 0 (reflection)", "generator point", "coordinate bound"}},
        Case{"order_overflow.json", Expect::Format, {"groups[0].generator.order", "expected an integer"}},
        Case{"empty_mesh.xml", Expect::Format, {"part 0 'a'", "meshes/empty.obj", "0 faces", "empty OBJ"}},
        Case{"huge_mesh_vertex.xml", Expect::Format, {"part 0 'a'", "meshes/huge_vertex.obj", "vertex 1", "coordinate bound"}},
        Case{"outside_mesh.xml",
             Expect::Format,
             {"part 0 'a'", "../etc/passwd", "outside the folder tree", "--allow-outside-meshes"}},
        Case{"absolute_mesh.xml", Expect::Format, {"part 0 'a'", "/etc/hostname", "outside the folder tree"}},
        Case{"mesh_is_folder.xml", Expect::Missing, {"node 'a'", "is a folder, not an OBJ file"}},
        Case{"several_unknown_nodes.xml",
             Expect::Format,
             {"3 problems", "edge 'a : ghost'", "unknown node 'ghost'", "edge 'spook : b'", "unknown node 'spook'", "group 0",
              "unknown node 'phantom'"}},
        Case{"several_unknown_parts.json",
             Expect::Format,
             {"contacts[0].parts[1]", "unknown part 'zz'", "contacts[1].parts[0]", "unknown part 'yy'", "groups[0].members[1]",
              "unknown part 'ghost'"}},
        Case{"xxe_entity.xml", Expect::Format, {":2:", "defines XML entities", "never expanded"}},
        Case{"billion_laughs.xml", Expect::Format, {":2:", "defines XML entities", "entity expansion"}},
        Case{"external_dtd.xml", Expect::Format, {":2:", "external DTD", "never fetched"}}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string name = info.param.file;
      for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return name;
    });

TEST(MalformedShape, TheReferenceFileOfTheCorpusIsValid) {
  // Guards the corpus itself: each malformed file differs from this valid one by one defect.
  const StructureGraph g = storage::read_shape(corpus() / "valid_reference.xml");
  EXPECT_EQ(g.part_count(), 2u);
  EXPECT_EQ(g.contacts.size(), 1u);
}

TEST(MalformedShape, BinaryGarbageAndMissingFilesAndUnknownExtensions) {
  const TempDir tmp;
  {
    std::ofstream out(tmp / "garbage.xml", std::ios::binary);
    for (int i = 0; i < 4096; ++i) out.put(static_cast<char>((i * 7919 + 13) % 256));
  }
  EXPECT_THROW((void)storage::read_shape(tmp / "garbage.xml"), FormatError);
  try {
    (void)storage::read_shape(tmp / "nowhere.xml");
    FAIL();
  } catch (const MissingInput& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.xml"), std::string::npos);
  }
  write_text(tmp / "shape.ply", "ply\n");
  EXPECT_THROW((void)storage::read_shape(tmp / "shape.ply"), FormatError);
  std::filesystem::create_directories(tmp / "dir.xml");
  EXPECT_THROW((void)storage::read_shape(tmp / "dir.xml"), MissingInput);
}

TEST(MalformedShape, InvalidGraphsAreReportedNotThrownByInspection) {
  // What `validate` prints: the graph that parsed and every structural problem, each named.
  const auto unknown = storage::inspect_shape(corpus() / "several_unknown_nodes.xml");
  ASSERT_EQ(unknown.issues.size(), 3u);
  EXPECT_EQ(unknown.graph.contacts.size(), 1u);  // the edges naming ghosts are left out
  EXPECT_EQ(unknown.graph.groups[GroupId(0)].members.size(), 2u);
  EXPECT_NE(unknown.issues[0].text().find(":6: edge 'a : ghost'"), std::string::npos) << unknown.issues[0].text();
  const auto passwd = storage::inspect_shape(corpus() / "outside_mesh.xml");
  ASSERT_EQ(passwd.issues.size(), 1u);
  EXPECT_FALSE(passwd.graph.parts[PartId(0)].mesh.has_value());  // never opened
  // The flag lifts the rule; /etc/passwd then parses as an OBJ without faces, which is invalid too.
  const auto allowed = storage::inspect_shape(corpus() / "outside_mesh.xml", {.allow_outside_meshes = true});
  ASSERT_EQ(allowed.issues.size(), 1u);
  EXPECT_NE(allowed.issues[0].message.find("empty OBJ"), std::string::npos) << allowed.issues[0].text();
  // Without loading meshes, the reference itself is still judged (so `convert` cannot copy it on).
  EXPECT_EQ(storage::inspect_shape(corpus() / "outside_mesh.xml", {.load_meshes = false}).issues.size(), 1u);
  EXPECT_TRUE(storage::inspect_shape(corpus() / "valid_reference.xml").issues.empty());
}

TEST(MalformedShape, MeshReferencesStayInTheShapesFolderTree) {
  EXPECT_TRUE(storage::mesh_reference_is_inside("meshes/a.obj"));
  EXPECT_TRUE(storage::mesh_reference_is_inside("meshes/../meshes/./a.obj"));
  EXPECT_TRUE(storage::mesh_reference_is_inside("a.obj"));
  EXPECT_FALSE(storage::mesh_reference_is_inside("../a.obj"));
  EXPECT_FALSE(storage::mesh_reference_is_inside("meshes/../../a.obj"));
  EXPECT_FALSE(storage::mesh_reference_is_inside("/etc/passwd"));
  // A symbolic link inside the folder that leads out of it is caught when the mesh is opened.
  const TempDir tmp;
  std::filesystem::create_directories(tmp / "shape" / "meshes");
  std::filesystem::create_directories(tmp / "elsewhere");
  write_text(tmp / "elsewhere" / "secret.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::filesystem::create_symlink(tmp / "elsewhere" / "secret.obj", tmp / "shape" / "meshes" / "leak.obj");
  std::string xml = read_text(corpus() / "valid_reference.xml");
  xml.replace(xml.find("<type>CURVE</type>"), 18, "<type>CURVE</type><mesh>meshes/leak.obj</mesh>");
  write_text(tmp / "shape" / "leak.xml", xml);
  const auto report = storage::inspect_shape(tmp / "shape" / "leak.xml");
  ASSERT_EQ(report.issues.size(), 1u);
  EXPECT_NE(report.issues[0].message.find("symbolic link"), std::string::npos) << report.issues[0].text();
  EXPECT_FALSE(report.graph.parts[PartId(0)].mesh.has_value());
  EXPECT_TRUE(storage::inspect_shape(tmp / "shape" / "leak.xml", {.allow_outside_meshes = true}).issues.empty());
  // A link that stays inside is fine.
  std::filesystem::copy_file(tmp / "elsewhere" / "secret.obj", tmp / "shape" / "meshes" / "real.obj");
  std::filesystem::remove(tmp / "shape" / "meshes" / "leak.obj");
  std::filesystem::create_symlink("real.obj", tmp / "shape" / "meshes" / "leak.obj");
  EXPECT_TRUE(storage::inspect_shape(tmp / "shape" / "leak.xml").issues.empty());
}

TEST(MalformedShape, SameNamedXmlAndJsonOfDifferentShapesAreRefused) {
  // Issue 14: x.xml and x.json of different content used to drop one of them silently.
  const TempDir tmp;
  const StructureGraph stool =
      storage::read_shape(source_dir() / "deploy" / "samples" / "bar_stool.json", {.load_meshes = false});
  storage::write_shape(stool, tmp / "c" / "stool.xml");
  storage::write_shape(stool, tmp / "c" / "stool.json");
  storage::write_shape(stool, tmp / "c" / "other.json");
  EXPECT_EQ(storage::find_shape_files(tmp / "c").size(), 2u);  // the same shape twice: counted once
  StructureGraph moved = stool;
  moved.parts[PartId(0)].controls()[0].x() += 0.01;
  storage::write_shape(moved, tmp / "c" / "stool.json");
  try {
    (void)storage::find_shape_files(tmp / "c");
    ADD_FAILURE() << "a differing twin was accepted";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'stool'"), std::string::npos) << m;
    EXPECT_NE(m.find("stool.xml"), std::string::npos) << m;
    EXPECT_NE(m.find("stool.json"), std::string::npos) << m;
    EXPECT_NE(m.find("different shapes"), std::string::npos) << m;
  }
}

TEST(MalformedShape, MissingMeshIsToleratedWhenNotRequired) {
  const StructureGraph g = storage::read_shape(corpus() / "missing_mesh.xml", {.require_meshes = false});
  EXPECT_FALSE(g.parts[PartId(0)].mesh.has_value());
  const StructureGraph h = storage::read_shape(corpus() / "missing_mesh.xml", {.load_meshes = false});
  EXPECT_EQ(h.parts[PartId(0)].mesh_path, "meshes/does_not_exist.obj");
}

TEST(CorrespondenceTxt, TruncatedFileNamesTheRecord) {
  try {
    (void)storage::read_correspondence_txt(corpus() / "truncated_correspondence.txt");
    FAIL();
  } catch (const FormatError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("truncated_correspondence.txt"), std::string::npos);
    EXPECT_NE(m.find("record 2"), std::string::npos) << m;
  }
}

TEST(CorrespondenceTxt, ScoredFormatWithUnmatchedIndices) {
  const auto m = storage::parse_correspondence_txt("hasScore 2 1 1\n1 A 2 B C 0.5\n1 D 1 E 0.25\n3 4\n", "mem.txt");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].target, (std::vector<std::string>{"B", "C"}));
  EXPECT_THROW((void)storage::parse_correspondence_txt("2\n1 A 1 B\n", "mem.txt"), FormatError);
  EXPECT_THROW((void)storage::parse_correspondence_txt("1\n1 A 1 B extra\n", "mem.txt"), FormatError);
  EXPECT_THROW((void)storage::parse_correspondence_txt("\n", "mem.txt"), FormatError);
  EXPECT_THROW((void)storage::parse_correspondence_txt("1\nx A 1 B\n", "mem.txt"), FormatError);
}

TEST(ObjIo, PolygonsNegativeIndicesSlashesAndRoundTrip) {
  const TriangleMesh m =
      storage::parse_obj("# quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 -1//1\n", "quad.obj");
  ASSERT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.faces[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
  EXPECT_NEAR(m.area(), 1.0, 1e-12);
  EXPECT_EQ(storage::parse_obj(storage::format_obj(m), "again.obj"), m);
  EXPECT_THROW((void)storage::parse_obj("v 0 0\n", "short.obj"), FormatError);
  EXPECT_THROW((void)storage::parse_obj("v 0 0 0\nf 1 1\n", "face.obj"), FormatError);
  EXPECT_THROW((void)storage::parse_obj("v 0 0 nan\n", "nan.obj"), FormatError);
}

TEST(ObjIo, RealChairMeshesLoad) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const TriangleMesh seat = storage::read_obj(dir / "Source" / "meshes" / "Seat.obj");
  EXPECT_EQ(seat.vertices.size(), 98u);
  EXPECT_EQ(seat.faces.size(), 192u);
}

TEST(WriteShape, UnwritableDestinationIsCannotCreateAndExistingFileSurvives) {
  const TempDir tmp;
  const StructureGraph g = storage::read_shape(corpus() / "valid_reference.xml");
  storage::write_shape(g, tmp / "keep.xml");
  const auto before = std::filesystem::file_size(tmp / "keep.xml");
  write_text(tmp / "blocker", "a file where a folder should be");
  EXPECT_THROW(storage::write_shape(g, tmp / "blocker" / "x.xml"), CannotCreate);
  EXPECT_THROW(storage::write_shape(g, tmp / "x.stl"), CannotCreate);
  EXPECT_EQ(std::filesystem::file_size(tmp / "keep.xml"), before);
  for (const auto& entry : std::filesystem::directory_iterator(tmp.path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << "temporary left behind";
}

}  // namespace
}  // namespace topomorph
