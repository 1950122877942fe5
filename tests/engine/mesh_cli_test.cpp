// SPDX-License-Identifier: GPL-3.0-or-later
// `topomorph mesh` and `topomorph transfer` as a user runs them: real processes, files on disk.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "core/blend/blend_order.h"
#include "core/blend/inbetween.h"
#include "core/geotopo/correspond.h"
#include "core/synthetic/collection.h"
#include "storage/blend_provenance.h"
#include "storage/correspondence_txt.h"
#include "storage/obj_io.h"
#include "storage/ply_io.h"
#include "storage/shape_io.h"
#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

CommandResult topomorph(const std::string& args) { return run_command("'" + topomorph_binary().string() + "' " + args); }

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// A generated shape on disk: its graph as JSON and one OBJ per part beside it.
std::filesystem::path save_with_meshes(StructureGraph g, const std::filesystem::path& dir, const std::string& stem) {
  std::filesystem::create_directories(dir / (stem + "_meshes"));
  for (PartId p : g.parts.ids()) {
    const std::string file = stem + "_meshes/" + std::to_string(p.index()) + ".obj";
    storage::write_obj(*g.parts[p].mesh, dir / file);
    g.parts[p].mesh_path = file;
  }
  const auto path = dir / (stem + ".json");
  storage::write_shape(g, path);
  return path;
}

// Why a mesh is not closed (every directed edge once, its reverse once), or "".
std::string closed_problem(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k)
      if (++directed[{f[static_cast<std::size_t>(k)], f[static_cast<std::size_t>((k + 1) % 3)]}] > 1) return "an edge used twice";
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first})) return "an open edge";
  return "";
}

struct InBetweenOnDisk {
  std::filesystem::path graph;
  StructureGraph inbetween;
  double scale = 1.0;
};

// Two generated chairs on disk and the in-between at t as blend-at writes it (graph + provenance).
InBetweenOnDisk write_inbetween(const TempDir& tmp, double t) {
  const GeneratedShape a = generate_shape(Category::Chair, {}, shape_seed(5, Category::Chair, 0));
  const GeneratedShape b = generate_shape(Category::Chair, {}, shape_seed(5, Category::Chair, 1));
  const auto sa = save_with_meshes(a.graph, tmp.path(), "a");
  const auto sb = save_with_meshes(b.graph, tmp.path(), "b");
  // The CLI reads the shapes back from disk: plan from the same bytes it will read.
  const StructureGraph ra = storage::read_shape(sa), rb = storage::read_shape(sb);
  const BlendPlan plan(ra, rb, correspond(ra, rb).correspondence);
  InBetweenOnDisk out;
  out.inbetween = evaluate_inbetween(plan, default_blend_order(plan), t).graph;
  out.scale = plan.scale();
  out.graph = tmp / "ib.json";
  storage::write_shape(out.inbetween, out.graph);
  storage::write_blend_provenance({.source = "a.json",
                                   .target = "b.json",
                                   .correspondence = storage::kGeoTopoCorrespondence,
                                   .t = t,
                                   .parts = {},
                                   .graph = out.graph});
  return out;
}

void expect_box_near(const Box3& got, const Box3& want, double slack) {
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(got.min()[a], want.min()[a], slack) << "axis " << a;
    EXPECT_NEAR(got.max()[a], want.max()[a], slack) << "axis " << a;
  }
}

TEST(MeshCli, InBetweenMeshIsClosedAndInItsBox) {
  const TempDir tmp;
  const InBetweenOnDisk ib = write_inbetween(tmp, 0.45);
  const auto r = topomorph("--json mesh " + q(ib.graph) + " --out " + q(tmp / "ib.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["mode"], "in-between");
  EXPECT_EQ(doc["parts"], ib.inbetween.part_count());
  EXPECT_GT(doc["reconstructed"].get<int>(), 0);
  const TriangleMesh m = storage::read_obj(tmp / "ib.obj");
  EXPECT_EQ(closed_problem(m), "");
  // The generated parts are at most 0.04ℓ thick: the surface box is the skeletons' within 0.05ℓ.
  expect_box_near(m.bounding_box(), ib.inbetween.bounding_box(), 0.05 * ib.scale);
  // PLY holds the same surface.
  ASSERT_EQ(topomorph("mesh " + q(ib.graph) + " --out " + q(tmp / "ib.ply")).exit_code, 0);
  const TriangleMesh p = storage::read_ply(tmp / "ib.ply");
  EXPECT_EQ(p.faces.size(), m.faces.size());
  EXPECT_LT((p.bounding_box().min() - m.bounding_box().min()).norm(), 1e-5);
}

TEST(MeshCli, TransferOntoItselfLeavesMeshesInPlace) {
  const TempDir tmp;
  const GeneratedShape a = generate_shape(Category::Table, {}, shape_seed(3, Category::Table, 0));
  const auto sa = save_with_meshes(a.graph, tmp.path(), "a");
  const auto r = topomorph("--json transfer " + q(sa) + " " + q(sa) + " --out " + q(tmp / "out" / "self.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const StructureGraph before = storage::read_shape(sa);
  const StructureGraph after = storage::read_shape(tmp / "out" / "self.json");
  ASSERT_EQ(after.part_count(), before.part_count());
  const double tolerance = 1e-6 * before.bounding_box().diagonal().norm();
  for (const Part& p : after.parts) {
    const auto id = before.find_part(p.name);
    ASSERT_TRUE(id.has_value()) << p.name;
    const TriangleMesh& m0 = *before.parts[*id].mesh;
    ASSERT_TRUE(p.mesh.has_value()) << p.name;
    ASSERT_EQ(p.mesh->vertices.size(), m0.vertices.size()) << p.name;
    double gap = 0.0;
    for (std::size_t i = 0; i < m0.vertices.size(); ++i) gap = std::max(gap, (p.mesh->vertices[i] - m0.vertices[i]).norm());
    EXPECT_LT(gap, tolerance) << p.name;
  }
  // The transferred graph meshes as a plain graph file.
  const auto m = topomorph("--json mesh " + q(tmp / "out" / "self.json") + " --out " + q(tmp / "self.obj"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(nlohmann::json::parse(m.out)["mode"], "graph");
}

// Volume of the intersection of two boxes (each padded by `pad`) over the smaller one's.
double overlap_ratio(Box3 a, Box3 b, double pad) {
  for (Box3* x : {&a, &b}) {
    x->extend(Vec3(x->min() - Vec3::Constant(pad)));
    x->extend(Vec3(x->max() + Vec3::Constant(pad)));
  }
  const Box3 i = a.intersection(b);
  return i.isEmpty() ? 0.0 : i.volume() / std::min(a.volume(), b.volume());
}

TEST(MeshCli, TransferOntoAnotherShapeLandsOnTheTarget) {
  const TempDir tmp;
  const GeneratedShape a = generate_shape(Category::Chair, {}, shape_seed(3, Category::Chair, 0));
  const GeneratedShape b = generate_shape(Category::Chair, {}, shape_seed(3, Category::Chair, 1));
  const auto sa = save_with_meshes(a.graph, tmp.path(), "a");
  const auto sb = save_with_meshes(b.graph, tmp.path(), "b");
  const auto r = topomorph("--json transfer " + q(sa) + " " + q(sb) + " --out " + q(tmp / "ab.xml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  const StructureGraph out = storage::read_shape(tmp / "ab.xml");
  const StructureGraph target = storage::read_shape(sb);
  ASSERT_EQ(doc["parts"].size(), out.part_count());
  // Every carried mesh (read back through the graph's mesh references) lies on the target part
  // it was fitted to.
  const double pad = 0.01 * target.bounding_box().diagonal().norm();
  for (const auto& p : doc["parts"]) {
    const auto part = out.find_part(p["part"].get<std::string>());
    const auto onto = target.find_part(p["target"].get<std::string>());
    ASSERT_TRUE(part && onto) << p.dump();
    ASSERT_TRUE(out.parts[*part].mesh.has_value()) << p.dump();
    EXPECT_GE(overlap_ratio(out.parts[*part].mesh->bounding_box(), target.parts[*onto].mesh->bounding_box(), pad), 0.3)
        << p.dump();
  }
}

TEST(MeshCli, BadInputGetsAClearMessageAndExitCode) {
  const TempDir tmp;
  const GeneratedShape a = generate_shape(Category::Table, {}, shape_seed(3, Category::Table, 0));
  // A part without a mesh: 65, naming the file and the part.
  StructureGraph bare = a.graph;
  const std::string first = bare.parts[PartId(0)].name;
  const auto path = save_with_meshes(bare, tmp.path(), "t");
  StructureGraph no_mesh = storage::read_shape(path);
  no_mesh.parts[PartId(0)].mesh_path.clear();
  storage::write_shape(no_mesh, tmp / "no_mesh.json");
  const auto r1 = topomorph("mesh " + q(tmp / "no_mesh.json") + " --out " + q(tmp / "x.obj"));
  EXPECT_EQ(r1.exit_code, 65) << r1.err;
  EXPECT_NE(r1.err.find("no_mesh.json"), std::string::npos) << r1.err;
  EXPECT_NE(r1.err.find("'" + first + "'"), std::string::npos) << r1.err;
  // A non-finite mesh vertex: 65 naming the part.
  TriangleMesh nan = *a.graph.parts[PartId(1)].mesh;
  nan.vertices[0].x() = std::numeric_limits<double>::quiet_NaN();
  write_text(tmp / "t_meshes" / "1.obj", storage::format_obj(nan));
  const auto r2 = topomorph("mesh " + q(path) + " --out " + q(tmp / "x.obj"));
  EXPECT_EQ(r2.exit_code, 65) << r2.err;
  // Named by its part (a NaN the OBJ reader accepts) or by its mesh file (one it rejects).
  EXPECT_TRUE(r2.err.find("'" + a.graph.parts[PartId(1)].name + "'") != std::string::npos ||
              r2.err.find("1.obj") != std::string::npos)
      << r2.err;
  // Output extension: usage (64).
  EXPECT_EQ(topomorph("mesh " + q(path) + " --out " + q(tmp / "x.stl")).exit_code, 64);
  // Missing graph file: 66.
  EXPECT_EQ(topomorph("mesh " + q(tmp / "absent.json") + " --out " + q(tmp / "x.obj")).exit_code, 66);
  // A provenance naming an unknown part, a t outside [0, 1], a missing source: 65, 65, 66.
  const InBetweenOnDisk ib = write_inbetween(tmp, 0.5);
  const auto sidecar = storage::blend_provenance_path(ib.graph);
  const auto provenance = [&](const char* source, double t, std::vector<std::string> parts) {
    storage::write_blend_provenance({.source = source,
                                     .target = "b.json",
                                     .correspondence = storage::kGeoTopoCorrespondence,
                                     .t = t,
                                     .parts = std::move(parts),
                                     .graph = ib.graph});
  };
  provenance("a.json", 0.5, {"no such part"});
  const auto r3 = topomorph("mesh " + q(ib.graph) + " --out " + q(tmp / "x.obj"));
  EXPECT_EQ(r3.exit_code, 65) << r3.err;
  EXPECT_NE(r3.err.find("no such part"), std::string::npos) << r3.err;
  write_text(sidecar, R"({"format":"topomorph-blend-at","version":1,"source":"a.json","target":"b.json","graph":"ib.json",)"
                      R"("correspondence":"geotopo","t":1.5,"parts":[]})");
  const auto r4 = topomorph("mesh " + q(ib.graph) + " --out " + q(tmp / "x.obj"));
  EXPECT_EQ(r4.exit_code, 65) << r4.err;
  EXPECT_NE(r4.err.find("t"), std::string::npos) << r4.err;
  provenance("gone.json", 0.5, {});
  EXPECT_EQ(topomorph("mesh " + q(ib.graph) + " --out " + q(tmp / "x.obj")).exit_code, 66);
  // A graph file that is not the in-between its provenance gives: 65.
  provenance("a.json", 0.9, {});
  const auto r5 = topomorph("mesh " + q(ib.graph) + " --out " + q(tmp / "x.obj"));
  EXPECT_EQ(r5.exit_code, 65) << r5.err;
  EXPECT_NE(r5.err.find("provenance"), std::string::npos) << r5.err;
  // transfer: a source part without a mesh (the NaN mesh above restored first).
  storage::write_obj(*a.graph.parts[PartId(1)].mesh, tmp / "t_meshes" / "1.obj");
  const auto r6 = topomorph("transfer " + q(tmp / "no_mesh.json") + " " + q(path) + " --out " + q(tmp / "y.json"));
  EXPECT_EQ(r6.exit_code, 65) << r6.err;
  EXPECT_NE(r6.err.find("'" + first + "'"), std::string::npos) << r6.err;
}

TEST(MeshCli, AuthorsChairPairInBetween) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const TempDir tmp;
  const StructureGraph s = storage::read_shape(dir / "Source" / "SimpleChair1.xml");
  const StructureGraph t = storage::read_shape(dir / "Target" / "shortChair01.xml");
  const BlendPlan plan(s, t, resolve_names(storage::read_correspondence_txt(dir / "correspondence.txt"), s, t));
  const StructureGraph ib = evaluate_inbetween(plan, default_blend_order(plan), 0.5).graph;
  storage::write_shape(ib, tmp / "chair.json");
  storage::write_blend_provenance({.source = dir / "Source" / "SimpleChair1.xml",
                                   .target = dir / "Target" / "shortChair01.xml",
                                   .correspondence = (dir / "correspondence.txt").string(),
                                   .t = 0.5,
                                   .parts = {},
                                   .graph = tmp / "chair.json"});
  const auto r = topomorph("--json mesh " + q(tmp / "chair.json") + " --out " + q(tmp / "chair.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TriangleMesh m = storage::read_ply(tmp / "chair.ply");
  EXPECT_GT(m.faces.size(), 1000u);
  expect_box_near(m.bounding_box(), ib.bounding_box(), 0.05 * plan.scale());
}

}  // namespace
}  // namespace topomorph
