// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph mesh GRAPH_FILE --out x.obj|x.ply` — the surface of an in-between written
// by `blend-at` (rebuilt from its provenance sidecar: meshes on demand), or of any graph file whose
// parts carry meshes.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/blend/blend_order.h"
#include "core/blend/inbetween_mesh.h"
#include "core/blend/part_blend.h"
#include "core/common/errors.h"
#include "core/geotopo/correspond.h"
#include "engine/cli/command.h"
#include "storage/blend_provenance.h"
#include "storage/correspondence_json.h"
#include "storage/correspondence_txt.h"
#include "storage/obj_io.h"
#include "storage/ply_io.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

struct MeshOptions {
  std::string graph;
  std::string out;
  std::string method = "implicit";
  std::size_t depth = 7;
};

bool is_ply(const std::filesystem::path& p) { return p.extension() == ".ply"; }

void write_mesh(const TriangleMesh& mesh, const std::filesystem::path& out) {
  if (is_ply(out))
    storage::write_ply(mesh, out);
  else
    storage::write_obj(mesh, out);
}

// Finite vertices and in-range faces, or an error naming the file and part.
void check_part_mesh(const TriangleMesh& mesh, const std::string& file, const std::string& part) {
  const std::string who = file + ": part '" + part + "'";
  if (mesh.faces.empty()) throw InvalidInput(who + ": its mesh has no faces");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite()) throw InvalidInput(who + ": mesh vertex " + std::to_string(i) + " is not finite");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (std::uint32_t v : mesh.faces[f])
      if (v >= mesh.vertices.size())
        throw InvalidInput(who + ": mesh face " + std::to_string(f) + " names vertex " + std::to_string(v));
}

Correspondence load_correspondence(const std::filesystem::path& file, const StructureGraph& source,
                                   const StructureGraph& target) {
  if (file.extension() == ".json") {
    const storage::CorrespondenceDocument doc = storage::read_correspondence_json(file);
    std::vector<NamedPartMatch> named;
    for (const auto& [s, t] : doc.pairs) named.push_back({{s}, {t}});
    return resolve_names(named, source, target);
  }
  return resolve_names(storage::read_correspondence_txt(file), source, target);
}

// The in-between the provenance describes, checked against the graph file's parts.
InBetween rebuild_inbetween(const BlendPlan& plan, const storage::BlendProvenance& p, const std::string& graph_file) {
  InBetween ib;
  if (p.parts.empty()) {
    ib = evaluate_inbetween(plan, default_blend_order(plan), p.t);
  } else {
    std::vector<PartId> ids;
    for (const std::string& name : p.parts) {
      const auto id = plan.source().find_part(name);
      if (!id)
        throw NotFound(graph_file + ": provenance names part '" + name + "' that source '" + plan.source().name + "' lacks");
      ids.push_back(*id);
    }
    ib = blend_parts(plan, ids, p.t);
  }
  const StructureGraph written = storage::read_shape(graph_file, {.load_meshes = false, .require_meshes = false});
  if (written.part_count() != ib.graph.part_count())
    throw InvalidInput(graph_file + ": has " + std::to_string(written.part_count()) +
                       " parts but its provenance gives an in-between of " + std::to_string(ib.graph.part_count()));
  const double tolerance = 1e-4 * plan.scale();
  for (const Part& part : ib.graph.parts) {
    const auto id = written.find_part(part.name);
    if (!id) throw InvalidInput(graph_file + ": lacks part '" + part.name + "' of the in-between its provenance gives");
    const Part& w = written.parts[*id];
    bool same = w.control_count() == part.control_count() && w.is_curve() == part.is_curve();
    for (std::size_t i = 0; same && i < w.control_count(); ++i) same = (w.controls()[i] - part.controls()[i]).norm() <= tolerance;
    if (!same) throw InvalidInput(graph_file + ": part '" + part.name + "' differs from the in-between its provenance gives");
  }
  return ib;
}

int run_mesh(const MeshOptions& o, const GlobalOptions& global) {
  const auto start = std::chrono::steady_clock::now();
  const std::filesystem::path sidecar = storage::blend_provenance_path(o.graph);
  TriangleMesh mesh;
  std::size_t parts = 0, reconstructed = 0;
  std::string mode;
  if (std::filesystem::exists(sidecar)) {
    mode = "in-between";
    storage::BlendProvenance p = storage::read_blend_provenance(o.graph);
    // blend-at writes absolute paths; relative ones are taken relative to the sidecar's folder.
    const std::filesystem::path dir = sidecar.parent_path();
    for (std::filesystem::path* f : {&p.source, &p.target})
      if (f->is_relative()) *f = dir / *f;
    const StructureGraph source = storage::read_shape(p.source);
    const StructureGraph target = storage::read_shape(p.target);
    for (const StructureGraph* g : {&source, &target})
      for (const Part& part : g->parts)
        if (part.mesh) check_part_mesh(*part.mesh, (g == &source ? p.source : p.target).string(), part.name);
    std::filesystem::path correspondence_file;
    if (p.correspondence != storage::kGeoTopoCorrespondence) {
      correspondence_file = p.correspondence;
      if (correspondence_file.is_relative()) correspondence_file = dir / correspondence_file;
    }
    const Correspondence c = correspondence_file.empty() ? correspond(source, target).correspondence
                                                         : load_correspondence(correspondence_file, source, target);
    const BlendPlan plan(source, target, c);
    const InBetween ib = rebuild_inbetween(plan, p, o.graph);
    const std::vector<BlendNodeId> nodes = nodes_to_reconstruct(plan, ib);
    const BlendSurfaces surfaces = prepare_blend_surfaces(plan, nodes);
    InBetweenMeshOptions options;
    options.reconstruct.method = o.method == "poisson" ? SurfaceMethod::Poisson : SurfaceMethod::ImplicitMesh;
    options.reconstruct.depth = o.depth;
    std::vector<TriangleMesh> meshes;
    for (InBetweenPartResult& r : mesh_inbetween(plan, surfaces, ib, options)) {
      reconstructed += r.how == InBetweenPartMesh::Reconstructed ? 1 : 0;
      meshes.push_back(std::move(r.mesh));
    }
    parts = meshes.size();
    mesh = merge_meshes(meshes);
  } else {
    mode = "graph";
    const StructureGraph g = storage::read_shape(o.graph);
    std::vector<TriangleMesh> meshes;
    for (const Part& part : g.parts) {
      if (!part.mesh)
        throw InvalidInput(o.graph + ": part '" + part.name + "' has no mesh (and no " + sidecar.filename().string() +
                           " beside it)");
      check_part_mesh(*part.mesh, o.graph, part.name);
      meshes.push_back(*part.mesh);
    }
    parts = meshes.size();
    mesh = merge_meshes(meshes);
  }
  write_mesh(mesh, o.out);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (global.json)
    std::cout << nlohmann::json{{"input", o.graph},
                                {"output", o.out},
                                {"mode", mode},
                                {"parts", parts},
                                {"reconstructed", reconstructed},
                                {"vertices", mesh.vertices.size()},
                                {"faces", mesh.faces.size()},
                                {"seconds", seconds}}
                     .dump()
              << "\n";
  else
    std::cerr << fmt::format("wrote {} ({} {} parts, {} reconstructed, {} vertices, {} faces, {:.2f} s)\n", o.out, parts, mode,
                             reconstructed, mesh.vertices.size(), mesh.faces.size(), seconds);
  return 0;
}

}  // namespace

void add_mesh_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto options = std::make_shared<MeshOptions>();
  CLI::App* cmd = app.add_subcommand("mesh",
                                     "The surface of an in-between written by blend-at (rebuilt from FILE.blend.json beside it), "
                                     "or of a graph file whose parts carry meshes");
  cmd->add_option("graph", options->graph, "Graph file (.xml or .json)")->required();
  cmd->add_option("--out", options->out, "Output mesh: .obj or .ply")->required()->check([](const std::string& s) {
    const auto ext = std::filesystem::path(s).extension();
    return ext == ".obj" || ext == ".ply" ? std::string() : std::string("the output must end in .obj or .ply");
  });
  cmd->add_option("--method", options->method,
                  "Surface of blended parts: implicit (default, CGAL Mesh_3) or poisson (CGAL Poisson)")
      ->check(CLI::IsMember({"implicit", "poisson"}));
  cmd->add_option("--depth", options->depth, "Resolution as a Poisson octree depth (the thesis: 7)")->check(CLI::Range(1, 10));
  cmd->footer(
      examples({"topomorph mesh inbetween.json --out inbetween.obj", "topomorph mesh transferred.json --out transferred.ply"}));
  cmd->callback([options, &global, &action] { action = [options, &global] { return run_mesh(*options, global); }; });
}

}  // namespace topomorph::engine
