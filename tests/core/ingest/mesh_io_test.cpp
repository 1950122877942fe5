// SPDX-License-Identifier: GPL-3.0-or-later
#include "storage/mesh_io.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/common/errors.h"
#include "storage/obj_io.h"
#include "storage/off_io.h"
#include "storage/ply_io.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

TriangleMesh two_triangles() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5}, {0, 1, 0.25}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(PlyIo, BinaryWriteReadsBackExactly) {
  const TriangleMesh m = two_triangles();
  EXPECT_EQ(storage::parse_ply(storage::format_ply(m), "mem.ply"), m);
  TempDir dir;
  storage::write_ply(m, dir / "sub" / "m.ply");
  EXPECT_EQ(storage::read_ply(dir / "sub" / "m.ply"), m);
  EXPECT_EQ(storage::read_mesh(dir / "sub" / "m.ply"), m);
}

TEST(PlyIo, ReadsAsciiWithExtraPropertiesAndElements) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nelement face 1\nproperty list uchar int vertex_indices\nelement edge 1\nproperty int v1\n"
      "property int v2\nend_header\n0 0 0 255\n1 0 0 255\n1 1 0.5 0\n0 1 0.25 7\n4 0 1 2 3\n0 1\n";
  const TriangleMesh m = storage::parse_ply(text, "hand.ply");
  EXPECT_EQ(m, two_triangles());  // the quad is fan-triangulated
}

TEST(PlyIo, ReadsBigEndianBinary) {
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  const auto put_be = [&bytes](auto value) {
    unsigned char raw[sizeof(value)];
    std::memcpy(raw, &value, sizeof(value));
    for (std::size_t k = sizeof(value); k-- > 0;) bytes.push_back(static_cast<char>(raw[k]));
  };
  for (double v : {0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0, 1.5}) put_be(v);
  bytes.push_back(3);
  for (std::uint32_t i : {0u, 1u, 2u}) put_be(i);
  const TriangleMesh m = storage::parse_ply(bytes, "be.ply");
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.vertices[2], Vec3(0, 3, 1.5));
  ASSERT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(m.faces[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
}

TEST(PlyIo, RejectsTruncatedOrOutOfRangeDataNamingTheFile) {
  const std::string bytes = storage::format_ply(two_triangles());
  try {
    (void)storage::parse_ply(bytes.substr(0, bytes.size() - 5), "cut.ply");
    FAIL() << "a truncated PLY was accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.ply"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ends early"), std::string::npos) << e.what();
  }
  const std::string bad =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n";
  EXPECT_THROW((void)storage::parse_ply(bad, "bad.ply"), FormatError);
  EXPECT_THROW((void)storage::parse_ply("solid cube\n", "stl.ply"), FormatError);
}

TEST(PlyIo, FacePartNumbersSplitTheMeshIntoParts) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\nelement face 2\n"
      "property list uchar int vertex_indices\nproperty int part\nend_header\n0 0 0\n1 0 0\n0 1 0\n5 5 5\n6 5 5\n3 0 1 2 7\n3 1 "
      "3 4 2\n";
  const auto parts = storage::parse_ply_parts(text, "seg.ply", "seg");
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].name, "2");
  EXPECT_EQ(parts[1].name, "7");
  EXPECT_EQ(parts[0].mesh.vertices.size(), 3u);  // only the vertices its faces use
  EXPECT_EQ(parts[0].mesh.vertices[1], Vec3(5, 5, 5));
  EXPECT_EQ(parts[1].mesh.faces.size(), 1u);
  EXPECT_EQ(storage::parse_ply_parts(storage::format_ply(two_triangles()), "one.ply", "one").front().name, "one");
}

TEST(OffIo, ReadsPolygonsSkippingColoursAndComments) {
  const std::string text =
      "COFF\n# a comment\n4 1 0\n0 0 0 1 0 0 1\n1 0 0 1 0 0 1\n1 1 0.5 1 0 0 1\n0 1 0.25 1 0 0 1\n4 0 1 2 3 255 0 0\n";
  EXPECT_EQ(storage::parse_off(text, "q.off"), two_triangles());
  EXPECT_THROW((void)storage::parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "bad.off"), FormatError);
  EXPECT_THROW((void)storage::parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n", "short.off"), FormatError);
  EXPECT_THROW((void)storage::parse_off("PLY\n", "not.off"), FormatError);
}

TEST(ObjParts, GroupsOrObjectsAreTheParts) {
  const std::string groups = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\ng Seat\nf 2 4 3\ng Leg\nf 1 2 4\ng Seat\nf 1 3 4\n";
  const auto parts = storage::parse_obj_parts(groups, "chair.obj", "chair");
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].name, "chair");  // faces before any name
  EXPECT_EQ(parts[1].name, "Seat");
  EXPECT_EQ(parts[1].mesh.faces.size(), 2u);  // a reopened group continues its part
  EXPECT_EQ(parts[2].name, "Leg");
  EXPECT_EQ(parts[2].mesh.vertices.size(), 3u);
  EXPECT_NE(parts[1].source.find("group 'Seat'"), std::string::npos);
  // With objects present, `g` lines no longer split parts.
  const auto objects =
      storage::parse_obj_parts("o A\nv 0 0 0\nv 1 0 0\nv 0 1 0\ng x\nf 1 2 3\ng y\nf 1 3 2\no B\nf 3 2 1\n", "o.obj", "o");
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].name, "A");
  EXPECT_EQ(objects[0].mesh.faces.size(), 2u);
  // The single-mesh reader keeps reading every face as one mesh, groups or not.
  EXPECT_EQ(storage::parse_obj(groups, "chair.obj").faces.size(), 4u);
  EXPECT_THROW((void)storage::parse_obj_parts("v 0 0 0\n", "empty.obj", "empty"), FormatError);
}

TEST(MeshIo, AFolderOfPartMeshesIsOnePartPerFileNamedByStem) {
  TempDir dir;
  storage::write_obj(two_triangles(), dir / "shape" / "Seat.obj");
  storage::write_ply(two_triangles(), dir / "shape" / "Leg.ply");
  write_text(dir / "shape" / "Back.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  write_text(dir / "shape" / "notes.txt", "not a mesh");
  const auto parts = storage::read_part_meshes(dir / "shape");
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].name, "Back");
  EXPECT_EQ(parts[1].name, "Leg");
  EXPECT_EQ(parts[2].name, "Seat");
  EXPECT_NE(parts[2].source.find("Seat.obj"), std::string::npos);

  storage::write_ply(two_triangles(), dir / "shape" / "Seat.ply");
  EXPECT_THROW((void)storage::read_part_meshes(dir / "shape"), FormatError);  // two files for 'Seat'
  EXPECT_THROW((void)storage::read_part_meshes(dir / "absent"), MissingInput);
  std::filesystem::create_directories(dir / "empty");
  EXPECT_THROW((void)storage::read_part_meshes(dir / "empty"), FormatError);
  EXPECT_THROW((void)storage::read_mesh_parts(dir / "shape" / "Back.off"), FormatError);  // OFF has no parts
  EXPECT_THROW(storage::write_mesh(two_triangles(), dir / "x.stl"), CannotCreate);
}

}  // namespace
}  // namespace topomorph
