// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph mesh GRAPH_FILE --out x.obj|x.ply` — the surface of an in-between written
// by `blend-at` (rebuilt from its provenance sidecar: meshes on demand), or of any graph file whose
// parts carry meshes; `topomorph mesh DIR|RESULTS --pair A B --path P --index I --out x.obj` — the
// surface of an in-between stored in a blend run (`blend --out DIR`, or RESULTS/blends/RUN of
// `blends RESULTS`).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/blend/blend_order.h"
#include "core/blend/inbetween_mesh.h"
#include "core/blend/part_blend.h"
#include "core/common/errors.h"
#include "core/geotopo/correspond.h"
#include "engine/cli/command.h"
#include "storage/blend_provenance.h"
#include "storage/blend_reader.h"
#include "storage/blend_store.h"
#include "storage/correspondence_json.h"
#include "storage/correspondence_txt.h"
#include "storage/obj_io.h"
#include "storage/ply_io.h"
#include "storage/result_schema.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

struct MeshOptions {
  std::string graph;
  std::string out;
  std::vector<std::string> pair;  ///< blend runs: SOURCE TARGET
  std::int64_t path = -1, index = -1;
  std::string run = storage::schema::kDefaultBlendRun;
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

// Throws InvalidInput unless `written` (what `what` names) has the parts of the recomputed `ib`, each
// within 1e-4 of the plan's scale.
void check_same_inbetween(const BlendPlan& plan, const InBetween& ib, const StructureGraph& written, const std::string& what,
                          const std::string& source) {
  if (written.part_count() != ib.graph.part_count())
    throw InvalidInput(what + ": has " + std::to_string(written.part_count()) + " parts but " + source + " an in-between of " +
                       std::to_string(ib.graph.part_count()));
  const double tolerance = 1e-4 * plan.scale();
  for (const Part& part : ib.graph.parts) {
    const auto id = written.find_part(part.name);
    if (!id) throw InvalidInput(what + ": lacks part '" + part.name + "' of the in-between " + source);
    const Part& w = written.parts[*id];
    bool same = w.control_count() == part.control_count() && w.is_curve() == part.is_curve();
    for (std::size_t i = 0; same && i < w.control_count(); ++i) same = (w.controls()[i] - part.controls()[i]).norm() <= tolerance;
    if (!same) throw InvalidInput(what + ": part '" + part.name + "' differs from the in-between " + source);
  }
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
  check_same_inbetween(plan, ib, written, graph_file, "its provenance gives");
  return ib;
}

/// A shape of a blend run with its meshes: read again from the file its manifest records (relative
/// paths as given, from the current folder), checked against the graph the run stored.
StructureGraph read_run_shape(const storage::BlendManifest& m, const std::string& name, const StructureGraph& stored,
                              const std::filesystem::path& run) {
  const auto it = std::find_if(m.shapes.begin(), m.shapes.end(), [&](const auto& s) { return s.name == name; });
  if (it == m.shapes.end()) throw StoreError(run.string() + ": manifest lacks shape " + name);
  std::error_code ec;
  if (it->path.empty() || !std::filesystem::exists(it->path, ec))
    throw MissingInput(
        fmt::format("{}: the meshes of shape {} are read from its file '{}', which does not exist (run from the "
                    "folder the run was made in)",
                    run.string(), name, it->path));
  StructureGraph g = storage::read_shape(it->path);
  bool same = g.part_count() == stored.part_count();
  for (std::size_t p = 0; same && p < g.part_count(); ++p) {
    const Part& a = g.parts[PartId(p)];
    const Part& b = stored.parts[PartId(p)];
    same = a.name == b.name && a.control_count() == b.control_count();
    for (std::size_t i = 0; same && i < a.control_count(); ++i) same = (a.controls()[i] - b.controls()[i]).norm() <= 1e-9;
  }
  if (!same)
    throw InvalidInput(fmt::format("{}: shape file '{}' differs from the graph of {} the run stored (changed since the run)",
                                   run.string(), it->path, name));
  for (const Part& part : g.parts)
    if (part.mesh) check_part_mesh(*part.mesh, it->path, part.name);
  return g;
}

/// `mesh DIR|RESULTS --pair A B --path P --index I`: the blend run folder, the pair's reader, the
/// in-between recomputed from the stored order at its stored t and checked against the stored graph.
struct StoredInBetween {
  std::unique_ptr<BlendPlan> plan;
  InBetween inbetween;
  std::string what;  ///< "RUN: A -> B path P in-between I"
};

StoredInBetween stored_inbetween(const MeshOptions& o) {
  namespace fs = std::filesystem;
  fs::path run = o.graph;
  std::error_code ec;
  if (!fs::exists(run / storage::schema::kBlendsFile, ec) && fs::is_directory(run / storage::schema::kBlendRunsDir, ec))
    run = run / storage::schema::kBlendRunsDir / o.run;
  if (o.path < 0 || o.index < 0) throw InvalidInput(run.string() + ": a blend run needs --path P and --index I");
  const storage::BlendReader reader =
      o.pair.empty() ? storage::BlendReader::open(run) : storage::BlendReader::open(run, o.pair[0], o.pair[1]);
  const auto path = static_cast<std::uint32_t>(o.path), index = static_cast<std::uint32_t>(o.index);
  if (path >= reader.paths().size())
    throw NotFound(fmt::format("{}: pair {} -> {} has no path {} (its paths are 0 to {})", run.string(), reader.source_name(),
                               reader.target_name(), path, reader.paths().size() - 1));
  const storage::BlendPathInfo& info = reader.paths()[path];
  if (!info.ok)
    throw NotFound(fmt::format("{}: pair {} -> {} path {} has no in-betweens ({})", run.string(), reader.source_name(),
                               reader.target_name(), path, info.error));
  const storage::BlendInBetweenInfo facts = reader.inbetween_info(path, index);  // NotFound with the kept indices
  const StructureGraph stored = reader.read_inbetween(path, index);
  const storage::BlendManifest m = storage::read_blend_manifest(run);
  const StructureGraph source = read_run_shape(m, reader.source_name(), reader.read_source(), run);
  const StructureGraph target = read_run_shape(m, reader.target_name(), reader.read_target(), run);
  const Correspondence c = storage::parse_blend_correspondence(reader.correspondence_json(), source, target,
                                                               run.string() + " correspondence of " + reader.source_name());
  StoredInBetween out;
  out.what =
      fmt::format("{}: {} -> {} path {} in-between {}", run.string(), reader.source_name(), reader.target_name(), path, index);
  out.plan = std::make_unique<BlendPlan>(source, target, c);
  out.inbetween = evaluate_inbetween(*out.plan, info.order, facts.t);
  check_same_inbetween(*out.plan, out.inbetween, stored, out.what, "recomputed from its stored order is");
  return out;
}

// The parts of an in-between meshed and merged, with how many were reconstructed.
struct WrittenMesh {
  TriangleMesh mesh;
  std::size_t parts = 0;
  std::size_t reconstructed = 0;
};

WrittenMesh mesh_of_inbetween(const BlendPlan& plan, const InBetween& ib, const MeshOptions& o) {
  const std::vector<BlendNodeId> nodes = nodes_to_reconstruct(plan, ib);
  const BlendSurfaces surfaces = prepare_blend_surfaces(plan, nodes);
  InBetweenMeshOptions options;
  options.reconstruct.method = o.method == "poisson" ? SurfaceMethod::Poisson : SurfaceMethod::ImplicitMesh;
  options.reconstruct.depth = o.depth;
  WrittenMesh out;
  std::vector<TriangleMesh> meshes;
  for (InBetweenPartResult& r : mesh_inbetween(plan, surfaces, ib, options)) {
    out.reconstructed += r.how == InBetweenPartMesh::Reconstructed ? 1 : 0;
    meshes.push_back(std::move(r.mesh));
  }
  out.parts = meshes.size();
  out.mesh = merge_meshes(meshes);
  return out;
}

// Writes the mesh to --out and reports it (`what` names a stored in-between, empty otherwise).
int write_and_report(const WrittenMesh& m, const MeshOptions& o, const GlobalOptions& global, const std::string& mode,
                     const std::string& what, std::chrono::steady_clock::time_point start) {
  write_mesh(m.mesh, o.out);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (global.json) {
    nlohmann::json j{{"input", o.graph},
                     {"output", o.out},
                     {"mode", mode},
                     {"parts", m.parts},
                     {"reconstructed", m.reconstructed},
                     {"vertices", m.mesh.vertices.size()},
                     {"faces", m.mesh.faces.size()},
                     {"seconds", seconds}};
    if (!what.empty()) j["inbetween"] = what;
    std::cout << j.dump() << "\n";
  } else {
    const std::string parts =
        what.empty() ? fmt::format("{} {} parts", m.parts, mode) : fmt::format("{}: {} parts", what, m.parts);
    std::cerr << fmt::format("wrote {} ({}, {} reconstructed, {} vertices, {} faces, {:.2f} s)\n", o.out, parts, m.reconstructed,
                             m.mesh.vertices.size(), m.mesh.faces.size(), seconds);
  }
  return 0;
}

int run_mesh(const MeshOptions& o, const GlobalOptions& global) {
  const auto start = std::chrono::steady_clock::now();
  if (std::filesystem::is_directory(o.graph)) {
    const StoredInBetween s = stored_inbetween(o);
    return write_and_report(mesh_of_inbetween(*s.plan, s.inbetween, o), o, global, "stored in-between", s.what, start);
  }
  if (!o.pair.empty() || o.path >= 0 || o.index >= 0)
    throw InvalidInput(o.graph + ": --pair, --path and --index select an in-between of a blend run folder, not of a graph file");
  const std::filesystem::path sidecar = storage::blend_provenance_path(o.graph);
  if (std::filesystem::exists(sidecar)) {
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
    return write_and_report(mesh_of_inbetween(plan, ib, o), o, global, "in-between", {}, start);
  }
  const StructureGraph g = storage::read_shape(o.graph);
  std::vector<TriangleMesh> meshes;
  for (const Part& part : g.parts) {
    if (!part.mesh)
      throw InvalidInput(o.graph + ": part '" + part.name + "' has no mesh (and no " + sidecar.filename().string() +
                         " beside it)");
    check_part_mesh(*part.mesh, o.graph, part.name);
    meshes.push_back(*part.mesh);
  }
  WrittenMesh m;
  m.parts = meshes.size();
  m.mesh = merge_meshes(meshes);
  return write_and_report(m, o, global, "graph", {}, start);
}

}  // namespace

void add_mesh_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto options = std::make_shared<MeshOptions>();
  CLI::App* cmd = app.add_subcommand("mesh",
                                     "The surface of an in-between written by blend-at (rebuilt from FILE.blend.json beside it), "
                                     "or of a graph file whose parts carry meshes");
  cmd->add_option("graph", options->graph,
                  "Graph file (.xml or .json), a blend run folder (blend --out), or a result store with blend runs")
      ->required();
  cmd->add_option("--pair", options->pair, "Blend runs: the pair SOURCE TARGET (optional when the run holds one pair)")
      ->expected(2);
  cmd->add_option("--path", options->path, "Blend runs: path index P")->check(CLI::NonNegativeNumber);
  cmd->add_option("--index", options->index, "Blend runs: in-between index I along path P (a kept one)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--run", options->run, "Result stores: the blend run RESULTS/blends/NAME")->capture_default_str();
  cmd->add_option("--out", options->out, "Output mesh: .obj or .ply")->required()->check([](const std::string& s) {
    const auto ext = std::filesystem::path(s).extension();
    return ext == ".obj" || ext == ".ply" ? std::string() : std::string("the output must end in .obj or .ply");
  });
  cmd->add_option("--method", options->method,
                  "Surface of blended parts: implicit (default, CGAL Mesh_3) or poisson (CGAL Poisson)")
      ->check(CLI::IsMember({"implicit", "poisson"}));
  cmd->add_option("--depth", options->depth, "Resolution as a Poisson octree depth (the thesis: 7)")->check(CLI::Range(1, 10));
  cmd->footer(
      examples({"topomorph mesh inbetween.json --out inbetween.obj", "topomorph mesh transferred.json --out transferred.ply",
                "topomorph mesh ab.blend --path 3 --index 7 --out ib.obj",
                "topomorph mesh chairs.results --pair chair_000 chair_004 --path 0 --index 2 --out ib.ply"}));
  cmd->callback([options, &global, &action] { action = [options, &global] { return run_mesh(*options, global); }; });
}

}  // namespace topomorph::engine
