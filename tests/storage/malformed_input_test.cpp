// SPDX-License-Identifier: GPL-3.0-or-later
// The bad-input corpus (tests/storage/malformed): every file gets a typed error whose message names
// the file and the element, field or id at fault — never a crash, never a silent wrong graph.
#include <gtest/gtest.h>

#include <fstream>

#include "core/common/errors.h"
#include "storage/correspondence_txt.h"
#include "storage/obj_io.h"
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
    ::testing::Values(Case{"truncated.xml", Expect::Format, {"not well-formed"}},
                      Case{"missing_controls.xml", Expect::Format, {"node 'a'", "<controls>"}},
                      Case{"wrong_point_count.xml", Expect::Format, {"node 'a'", "promise 3 points, found 2"}},
                      Case{"nan_point.xml", Expect::Format, {"node 'a'", "<point> 0", "not finite"}},
                      Case{"inf_point.xml", Expect::Format, {"node 'a'", "not finite"}},
                      Case{"unknown_node_in_edge.xml", Expect::Format, {"edge 'a : ghost'", "unknown node 'ghost'"}},
                      Case{"unknown_node_in_group.xml", Expect::Format, {"group 0", "unknown node 'phantom'"}},
                      Case{"empty.xml", Expect::Format, {"empty file"}},
                      Case{"whitespace_only.xml", Expect::Format, {"empty file"}},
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
                      Case{"truncated.json", Expect::Format, {"not valid JSON"}}),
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
