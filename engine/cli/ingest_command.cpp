// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph ingest` — segmented part meshes → structure graphs (issue 16).
//   one shape:  INPUT (a folder of part meshes, or one OBJ / PLY with parts) → --out SHAPE.xml|.json
//   collection: --collection DIR → --out OUTDIR/<shape>.xml, one per sub-folder or mesh file of DIR
// Part meshes are written as OBJ copies in topomorph's frame (z up, metres) beside the graph, in
// meshes/<shape>/<part>.obj, and referenced from it.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "core/common/errors.h"
#include "core/ingest/ingest_shape.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "scheduler/local_executor.h"
#include "scheduler/progress.h"
#include "storage/mesh_io.h"
#include "storage/obj_io.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

namespace fs = std::filesystem;

// The ingestion parameters a user may set; everything else keeps IngestOptions' defaults.
struct IngestFlags {
  std::string up = "z";
  double scale = 1.0;
  bool allow_disconnected = false;
  bool no_skeleton = false;
  double contact_tolerance = IngestOptions{}.contacts.tolerance;
  double sheet_aspect = IngestOptions{}.classify.sheet_aspect;
  std::size_t curve_controls = IngestOptions{}.curve.controls;

  [[nodiscard]] UpAxis up_axis() const { return up == "y" ? UpAxis::Y : UpAxis::Z; }
  [[nodiscard]] IngestOptions options() const {
    IngestOptions o;
    o.allow_disconnected = allow_disconnected;
    o.use_skeleton = !no_skeleton;
    o.contacts.tolerance = contact_tolerance;
    o.classify.sheet_aspect = sheet_aspect;
    o.curve.controls = curve_controls;
    return o;
  }
};

void add_ingest_flags(CLI::App& cmd, IngestFlags& f) {
  cmd.add_option("--up", f.up, "The input's up axis: z, or y (turned so +y becomes +z)")
      ->capture_default_str()
      ->check(CLI::IsMember({"z", "y"}));
  cmd.add_option("--scale", f.scale, "Input units to metres (e.g. 0.001 for millimetres)")
      ->capture_default_str()
      ->check(finite_in(1e-9, 1e9));
  cmd.add_flag(
      "--allow-disconnected", f.allow_disconnected,
      "Keep parts that touch nothing: write the graph and name the loose parts as issues (exit 0) instead of failing (exit 65)");
  cmd.add_flag("--no-skeleton", f.no_skeleton, "Principal-axis paths for every part instead of the mean-curvature-flow skeleton");
  cmd.add_option("--contact-tolerance", f.contact_tolerance,
                 "Parts touch within this fraction of the shape's bounding-box diagonal")
      ->capture_default_str()
      ->check(finite_in(0.0, 0.2));
  cmd.add_option("--sheet-aspect", f.sheet_aspect,
                 "A part is a sheet when its cross-sections are this many times wider than thick")
      ->capture_default_str()
      ->check(finite_in(1.0, 100.0));
  cmd.add_option("--curve-controls", f.curve_controls, "Control points per fitted curve (the authors' data: 28-38)")
      ->capture_default_str()
      ->check(CLI::Range(4, 200));
}

struct IngestCommandOptions {
  std::string input;
  std::string out;
  std::string collection;  ///< --collection DIR (instead of INPUT)
  std::string format = "xml";
  std::size_t threads = 0;
  IngestFlags flags;
};

// A part name as a file name: letters, digits, '.', '-', '_' kept, anything else '_'.
std::string file_stem_for(const std::string& name) {
  std::string out;
  for (unsigned char c : name) out += std::isalnum(c) || c == '.' || c == '-' || c == '_' ? static_cast<char>(c) : '_';
  if (out.empty() || out == "." || out == "..") out = "part";
  return out;
}

// Writes the part meshes under meshes/<stem>/ beside `out`, points the parts at them, writes the graph.
void write_ingested(StructureGraph& graph, const fs::path& out) {
  const fs::path dir = out.parent_path();
  const std::string stem = out.stem().string();
  std::set<std::string> taken;
  for (Part& part : graph.parts) {
    std::string file = file_stem_for(part.name);
    for (int k = 2; !taken.insert(file).second; ++k) file = file_stem_for(part.name) + "-" + std::to_string(k);
    const fs::path relative = fs::path("meshes") / stem / (file + ".obj");
    storage::write_obj(*part.mesh, dir / relative);
    part.mesh_path = relative.generic_string();
  }
  storage::write_shape(graph, out);
}

nlohmann::ordered_json summary_json(const IngestResult& r, const std::string& output) {
  nlohmann::ordered_json j;
  j["shape"] = r.graph.name;
  j["output"] = output;
  j["parts"] = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < r.parts.size(); ++k) {
    const PartReport& p = r.parts[k];
    const Part& part = r.graph.parts[PartId(k)];
    j["parts"].push_back({{"id", p.name},
                          {"kind", to_string(p.kind)},
                          {"controls", part.is_curve() ? std::to_string(part.control_count())
                                                       : fmt::format("{}x{}", part.sheet().count_u(), part.sheet().count_v())},
                          {"aspect", p.measure.aspect},
                          {"path", to_string(p.path)},
                          {"fallback", p.fallback}});
  }
  j["contacts"] = nlohmann::ordered_json::array();
  for (const Contact& c : r.graph.contacts)
    j["contacts"].push_back({{"parts", {r.graph.parts[c.a].name, r.graph.parts[c.b].name}}, {"kind", to_string(c.kind)}});
  j["groups"] = nlohmann::ordered_json::array();
  for (const SymmetryGroup& g : r.graph.groups) {
    nlohmann::ordered_json members = nlohmann::ordered_json::array();
    for (PartId p : g.members) members.push_back(r.graph.parts[p].name);
    j["groups"].push_back({{"kind", to_string(g.kind)}, {"members", members}});
  }
  j["issues"] = nlohmann::ordered_json::array();
  for (const ValidationIssue& i : r.issues) j["issues"].push_back(i.text());
  return j;
}

void print_summary(const IngestResult& r, const std::string& output) {
  std::cout << fmt::format("shape {}: {} parts, {} contacts, {} groups -> {}\n\n", r.graph.name, r.graph.part_count(),
                           r.graph.contacts.size(), r.graph.groups.size(), output);
  std::cout << fmt::format("{:<24} {:<6} {:>8} {:>7}  {}\n", "part", "kind", "controls", "aspect", "path");
  for (std::size_t k = 0; k < r.parts.size(); ++k) {
    const PartReport& p = r.parts[k];
    const Part& part = r.graph.parts[PartId(k)];
    const std::string controls = part.is_curve() ? std::to_string(part.control_count())
                                                 : fmt::format("{}x{}", part.sheet().count_u(), part.sheet().count_v());
    std::cout << fmt::format("{:<24} {:<6} {:>8} {:>7.2f}  {}{}\n", p.name, to_string(p.kind), controls, p.measure.aspect,
                             to_string(p.path), p.fallback.empty() ? "" : " (" + p.fallback + ")");
  }
  std::cout << "\ncontacts:";
  for (const Contact& c : r.graph.contacts)
    std::cout << fmt::format(" {}-{}{}", r.graph.parts[c.a].name, r.graph.parts[c.b].name,
                             c.kind == ContactKind::Line ? "(line)" : "");
  std::cout << "\ngroups:";
  for (const SymmetryGroup& g : r.graph.groups) {
    std::cout << " " << to_string(g.kind) << "{";
    for (std::size_t k = 0; k < g.members.size(); ++k) std::cout << (k ? " " : "") << r.graph.parts[g.members[k]].name;
    std::cout << "}";
  }
  std::cout << "\n";
  for (const ValidationIssue& i : r.issues) std::cout << "issue: " << i.text() << "\n";
}

// Reads one shape's part meshes and brings them into topomorph's frame.
std::vector<PartMesh> load_parts(const fs::path& input, const IngestFlags& flags) {
  std::vector<PartMesh> parts = storage::read_part_meshes(input);
  const Affine3 map = input_transform(flags.up_axis(), flags.scale);
  for (PartMesh& p : parts) p.mesh.transform(map);
  return parts;
}

void check_output_extension(const fs::path& out) {
  const std::string ext = out.extension().string();
  if (ext != ".xml" && ext != ".json") throw CannotCreate("--out " + out.string() + ": the graph must be .xml or .json");
}

int run_single(const IngestCommandOptions& o, const GlobalOptions& global) {
  const fs::path out = o.out;
  check_output_extension(out);
  const fs::path input = o.input;
  std::string name = out.stem().string();
  IngestResult result = ingest_shape(name, load_parts(input, o.flags), o.flags.options());
  write_ingested(result.graph, out);
  if (global.json)
    std::cout << summary_json(result, out.string()).dump() << "\n";
  else
    print_summary(result, out.string());
  for (const ValidationIssue& i : result.issues) spdlog::warn("{}: {}", out.string(), i.text());
  return kExitOk;
}

struct ShapeOutcome {
  std::string name;
  bool ok = false;
  int code = kExitOk;
  std::string error;
  std::size_t parts = 0, contacts = 0, groups = 0, issues = 0;
  double seconds = 0.0;
};

int run_collection(const IngestCommandOptions& o, const GlobalOptions& global) {
  const fs::path dir = o.collection, out_dir = o.out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw MissingInput(dir.string() + ": not a folder (--collection needs a folder of shapes)");
  if (o.format != "xml" && o.format != "json") throw InvalidInput("--format: '" + o.format + "' is neither xml nor json");
  // A shape is a sub-folder holding mesh files, or an OBJ / PLY file with parts.
  std::vector<fs::path> shapes;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path& p = entry.path();
    if (p.filename().string().starts_with(".")) continue;
    const std::string ext = p.extension().string();
    if (entry.is_directory(ec) ||
        (entry.is_regular_file(ec) && (ext == ".obj" || ext == ".ply" || ext == ".OBJ" || ext == ".PLY")))
      shapes.push_back(p);
  }
  std::sort(shapes.begin(), shapes.end());
  if (shapes.empty()) throw FormatError(dir.string() + ": no shapes (sub-folders of part meshes, or .obj / .ply files)");
  fs::create_directories(out_dir, ec);
  if (ec) throw CannotCreate(out_dir.string() + ": " + ec.message());

  std::vector<ShapeOutcome> outcomes(shapes.size());
  std::atomic<std::size_t> done{0};
  const scheduler::LocalExecutor executor(o.threads);
  const IngestOptions options = o.flags.options();
  std::thread worker([&] {
    executor.for_each_index(shapes.size(), [&](std::size_t i) {
      ShapeOutcome& r = outcomes[i];
      r.name = shapes[i].stem().string();
      const auto start = std::chrono::steady_clock::now();
      try {
        IngestResult result = ingest_shape(r.name, load_parts(shapes[i], o.flags), options);
        write_ingested(result.graph, out_dir / (r.name + "." + o.format));
        r.ok = true;
        r.parts = result.graph.part_count();
        r.contacts = result.graph.contacts.size();
        r.groups = result.graph.groups.size();
        r.issues = result.issues.size();
      } catch (...) {
        const char* kind = "error";
        r.code = exit_code_for_current_exception(&kind);
        try {
          throw;
        } catch (const std::exception& e) {
          r.error = std::string(kind) + ": " + e.what();
        } catch (...) {
          r.error = kind;
        }
      }
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ++done;
    });
  });
  scheduler::ProgressReporter progress(shapes.size(), 0,
                                       {.is_tty = scheduler::ProgressReporter::stderr_is_tty(), .quiet = global.json});
  while (done.load() < shapes.size()) {
    progress.update(done.load());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  worker.join();
  progress.update(done.load());
  progress.finish();

  std::size_t failed = 0;
  int code = kExitOk;
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const ShapeOutcome& r : outcomes) {
    if (!r.ok) {
      ++failed;
      if (code == kExitOk) code = r.code;
      spdlog::error("{}: {}", r.name, r.error);
    }
    j.push_back({{"shape", r.name},
                 {"ok", r.ok},
                 {"error", r.error},
                 {"parts", r.parts},
                 {"contacts", r.contacts},
                 {"groups", r.groups},
                 {"issues", r.issues},
                 {"seconds", r.seconds}});
  }
  if (global.json) {
    std::cout << nlohmann::ordered_json{{"collection", dir.string()}, {"out", out_dir.string()}, {"shapes", j}}.dump() << "\n";
  } else {
    std::cout << fmt::format("ingested {} of {} shapes from {} into {}\n", shapes.size() - failed, shapes.size(), dir.string(),
                             out_dir.string());
    for (const ShapeOutcome& r : outcomes)
      if (r.ok)
        std::cout << fmt::format("  {:<24} {:>3} parts {:>3} contacts {:>3} groups  {:.3f} s\n", r.name, r.parts, r.contacts,
                                 r.groups, r.seconds);
  }
  return code;
}

}  // namespace

void add_ingest_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<IngestCommandOptions>();
  CLI::App* cmd =
      app.add_subcommand("ingest", "Segmented part meshes → a structure graph (curves, sheets, contacts, symmetry groups)");
  cmd->add_option("input", o->input,
                  "A folder with one mesh per part (.obj/.ply/.off; the stem is the part id), or one .obj (groups or "
                  "objects) / .ply (per-face 'part' numbers) file");
  cmd->add_option("--out", o->out, "The graph to write (.xml TopoBlender or .json native); with --collection, the output folder")
      ->required();
  cmd->add_option("--collection", o->collection,
                  "Instead of INPUT: a folder of such shapes, each ingested (in parallel) into OUTDIR/<shape>.<format>");
  cmd->add_option("--format", o->format, "With --collection: xml or json")
      ->capture_default_str()
      ->check(CLI::IsMember({"xml", "json"}));
  cmd->add_option("--threads", o->threads, "With --collection: worker threads (0 = all cores)")->check(thread_count());
  add_ingest_flags(*cmd, o->flags);
  cmd->footer(examples({"topomorph ingest ../shared/data/topoblend-CB1_CB2/Source/meshes --out chair.xml",
                        "topomorph ingest scan.obj --up y --scale 0.01 --out scan.json",
                        "topomorph ingest --collection shapes/ --out graphs/ --threads 2"}));
  cmd->callback([o, &global, &action] {
    if (o->input.empty() == o->collection.empty())
      throw CLI::ValidationError("ingest", "expected INPUT (one shape) or --collection DIR, exactly one of them");
    action = [o, &global] { return o->collection.empty() ? run_single(*o, global) : run_collection(*o, global); };
  });
}

}  // namespace topomorph::engine
