// SPDX-License-Identifier: GPL-3.0-or-later
// `topomorph ingest` through the real binary: outputs, the collection mode, exit codes.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "storage/obj_io.h"
#include "storage/ply_io.h"
#include "storage/shape_io.h"
#include "tests/core/ingest/ingest_builders.h"
#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

void write_table(const std::filesystem::path& dir) {
  for (const PartMesh& p : small_table()) storage::write_obj(p.mesh, dir / (p.name + ".obj"));
}

CommandResult ingest(const std::string& args, const std::string& global = "") {
  return run_command(topomorph_binary().string() + " " + global + " ingest " + args);
}

TEST(IngestCli, WritesAGraphWithMeshCopiesThatReadsBack) {
  TempDir dir;
  write_table(dir / "table");
  const CommandResult r = ingest((dir / "table").string() + " --out " + (dir / "out" / "table.xml").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("shape table: 5 parts, 4 contacts, 2 groups"), std::string::npos) << r.out;
  const StructureGraph g = storage::read_shape(dir / "out" / "table.xml");
  EXPECT_EQ(g.part_count(), 5u);
  EXPECT_EQ(g.parts[PartId(0)].mesh_path, "meshes/table/leg_bl.obj");
  EXPECT_TRUE(g.parts[PartId(0)].mesh.has_value());
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "meshes" / "table" / "top.obj"));
}

TEST(IngestCli, YUpCentimetreInputIsTurnedAndScaled) {
  TempDir dir;
  for (PartMesh p : small_table()) {
    Affine3 to_input = Affine3::Identity();
    to_input.linear() << 100, 0, 0, 0, 0, 100, 0, -100, 0;  // z-up metres → y-up centimetres
    p.mesh.transform(to_input);
    storage::write_ply(p.mesh, dir / "in" / (p.name + ".ply"));
  }
  const CommandResult r = ingest((dir / "in").string() + " --up y --scale 0.01 --out " + (dir / "t.json").string(), "--json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const StructureGraph g = storage::read_shape(dir / "t.json");
  EXPECT_NEAR(g.height(), 0.7, 0.03);  // the table stands 0.7 m tall along z again
  EXPECT_NE(r.out.find("\"kind\":\"sheet\""), std::string::npos);
}

TEST(IngestCli, ExitCodesForMissingBadAndDisconnectedInput) {
  TempDir dir;
  EXPECT_EQ(ingest((dir / "absent").string() + " --out " + (dir / "x.xml").string()).exit_code, 66);
  write_text(dir / "broken" / "a.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  const CommandResult bad = ingest((dir / "broken").string() + " --out " + (dir / "x.xml").string());
  EXPECT_EQ(bad.exit_code, 65);
  EXPECT_NE(bad.err.find("a.obj"), std::string::npos) << bad.err;

  write_table(dir / "loose");
  storage::write_obj(box_mesh({3, 3, 0}, {3.1, 3.1, 0.5}), dir / "loose" / "lamp.obj");
  const CommandResult loose = ingest((dir / "loose").string() + " --out " + (dir / "l.xml").string());
  EXPECT_EQ(loose.exit_code, 65);
  EXPECT_NE(loose.err.find("'lamp'"), std::string::npos) << loose.err;
  const CommandResult allowed = ingest((dir / "loose").string() + " --allow-disconnected --out " + (dir / "l.xml").string());
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
  EXPECT_NE(allowed.out.find("issue: part 0 'lamp': touches no other part"), std::string::npos) << allowed.out;
  EXPECT_EQ(ingest((dir / "loose").string() + " --out " + (dir / "l.stl").string()).exit_code, 73);
  EXPECT_EQ(ingest((dir / "loose").string() + " --up x --out " + (dir / "l.xml").string()).exit_code, 64);
}

TEST(IngestCli, CollectionModeIngestsEveryShapeAndReportsFailures) {
  TempDir dir;
  write_table(dir / "shapes" / "table_a");
  write_table(dir / "shapes" / "table_b");
  // One OBJ whose groups are the parts.
  std::string obj;
  std::size_t offset = 0;
  for (const PartMesh& p : small_table()) {
    obj += "g " + p.name + "\n";
    for (const Vec3& v : p.mesh.vertices)
      obj += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
    for (const auto& f : p.mesh.faces)
      obj += "f " + std::to_string(f[0] + 1 + offset) + " " + std::to_string(f[1] + 1 + offset) + " " +
             std::to_string(f[2] + 1 + offset) + "\n";
    offset += p.mesh.vertices.size();
  }
  write_text(dir / "shapes" / "table_c.obj", obj);
  const CommandResult ok =
      ingest("--collection " + (dir / "shapes").string() + " --threads 2 --out " + (dir / "graphs").string());
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("ingested 3 of 3 shapes"), std::string::npos) << ok.out;
  for (const char* name : {"table_a", "table_b", "table_c"}) {
    const StructureGraph g = storage::read_shape(dir / "graphs" / (std::string(name) + ".xml"));
    EXPECT_EQ(g.part_count(), 5u) << name;
    EXPECT_EQ(g.contacts.size(), 4u) << name;
  }
  write_text(dir / "shapes" / "broken" / "a.obj", "v 0 0 0\n");
  const CommandResult partial = ingest("--collection " + (dir / "shapes").string() + " --out " + (dir / "graphs2").string());
  EXPECT_EQ(partial.exit_code, 65);  // one bad shape fails the run, the others are still written
  EXPECT_TRUE(std::filesystem::exists(dir / "graphs2" / "table_a.xml"));
  EXPECT_NE(partial.err.find("broken"), std::string::npos) << partial.err;
}

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The CGAL skeleton orders its work by element address; with malloc, a part skeletonized on a
// thread that had done other work first came out ~1e-4 m apart, so graphs depended on threads.
TEST(IngestCli, CollectionBytesDoNotDependOnTheThreadCount) {
  TempDir dir;
  const CommandResult generated =
      run_command(topomorph_binary().string() + " generate --category chair --count 3 --seed 5 --out " + (dir / "gen").string());
  ASSERT_EQ(generated.exit_code, 0) << generated.err;
  const std::filesystem::path meshes = dir / "gen" / "chair" / "meshes";
  for (const char* run : {"one", "two", "two_again"}) {
    const std::string threads = std::string(run) == "one" ? "1" : "2";
    const CommandResult r =
        ingest("--collection " + meshes.string() + " --format json --threads " + threads + " --out " + (dir / run).string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::size_t compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "one")) {
    if (entry.path().extension() != ".json") continue;
    const std::string one = file_bytes(entry.path());
    EXPECT_EQ(one, file_bytes(dir / "two" / entry.path().filename())) << entry.path().filename();
    EXPECT_EQ(one, file_bytes(dir / "two_again" / entry.path().filename())) << entry.path().filename();
    ++compared;
  }
  EXPECT_EQ(compared, 3u);
}

TEST(IngestCli, TheAuthorsSourceChairFromItsMeshes) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(pair);
  TempDir dir;
  const CommandResult r = ingest((pair / "Source" / "meshes").string() + " --out " + (dir / "chair.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const StructureGraph g = storage::read_shape(dir / "chair.json");
  EXPECT_EQ(g.part_count(), 12u);
  EXPECT_EQ(g.parts[g.part_id("Seat")].kind(), PartKind::Sheet);
  EXPECT_EQ(g.parts[g.part_id("Back")].kind(), PartKind::Sheet);
  EXPECT_EQ(g.parts[g.part_id("LegFrontLeft")].kind(), PartKind::Curve);
}

}  // namespace
}  // namespace topomorph
