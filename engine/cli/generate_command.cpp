// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph generate` — writes a procedural benchmark collection with ground truth:
//   DIR/collection.json                              what was generated (format "topomorph-collection")
//   DIR/<category>/<name>.xml                        the graph, original TopoBlender XML
//   DIR/<category>/<name>.labels                     its ground-truth part labels
//   DIR/<category>/meshes/<name>/<part id>.obj       one closed mesh per part, referenced by the XML
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "core/synthetic/collection.h"
#include "engine/cli/command.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/json_fields.h"
#include "storage/labels_io.h"
#include "storage/obj_io.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

namespace fs = std::filesystem;

constexpr int kCollectionVersion = 1;

struct GenerateOptions {
  std::string category = "all";
  std::size_t count = 15;
  std::uint64_t seed = kDefaultSeed;
  bool exact = false;
  bool no_turns = false;
  bool force = false;
  std::string out;
};

CollectionSpec spec_of(const GenerateOptions& o) {
  CollectionSpec spec;
  if (o.category != "all") {
    const auto c = parse_category(o.category);
    if (!c) throw InvalidInput("--category: '" + o.category + "' is not chair, table, bed, velocipede, airplane or all");
    spec.categories = {*c};
  }
  spec.count = o.count;
  spec.seed = o.seed;
  spec.shape.exact = o.exact;
  spec.shape.random_turns = !o.no_turns;
  return spec;
}

// The spec part of the manifest: two runs with equal specs write byte-identical collections.
nlohmann::ordered_json spec_json(const CollectionSpec& spec) {
  nlohmann::ordered_json j;
  j["format"] = "topomorph-collection";
  j["version"] = kCollectionVersion;
  j["categories"] = nlohmann::ordered_json::array();
  for (Category c : spec.categories) j["categories"].push_back(to_string(c));
  j["count"] = spec.count;
  j["seed"] = spec.seed;
  j["exact"] = spec.shape.exact;
  j["turns"] = spec.shape.random_turns;
  return j;
}

bool same_spec(const nlohmann::json& existing, const nlohmann::ordered_json& wanted) {
  for (const char* key : {"format", "version", "categories", "count", "seed", "exact", "turns"})
    if (!existing.contains(key) || existing[key] != nlohmann::json(wanted[key])) return false;
  return true;
}

// Refuses to write into a non-empty folder unless it holds a collection of the same spec (a rerun
// or a resumed interrupted run) or --force is given; a file in the way is never replaced.
void check_destination(const fs::path& dir, const nlohmann::ordered_json& wanted, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw CannotCreate(dir.string() + ": exists and is not a folder");
  if (!fs::exists(dir, ec) || fs::is_empty(dir, ec) || force) return;
  const fs::path manifest = dir / "collection.json";
  if (!fs::exists(manifest, ec))
    throw CannotCreate(
        dir.string() +
        ": folder is not empty and holds no collection.json; choose an empty or new --out, or pass --force to write into it");
  nlohmann::json existing;
  try {
    existing = nlohmann::json::parse(storage::read_file(manifest));
  } catch (const nlohmann::json::exception&) {
    throw CannotCreate(manifest.string() + ": not a readable collection manifest; pass --force to overwrite the collection");
  }
  if (!existing.is_object() || !same_spec(existing, wanted))
    throw CannotCreate(dir.string() + ": holds a different collection (" +
                       storage::member_or<std::string>(existing, "format", "?") + ", seed " +
                       (existing.contains("seed") ? existing["seed"].dump() : std::string("?")) + ", count " +
                       (existing.contains("count") ? existing["count"].dump() : std::string("?")) +
                       "); choose another --out, or pass --force to overwrite it");
}

void write_manifest(const fs::path& dir, nlohmann::ordered_json manifest, const std::vector<CollectionShape>& shapes,
                    bool complete) {
  manifest["complete"] = complete;
  manifest["shapes"] = nlohmann::ordered_json::array();
  if (complete)
    for (const CollectionShape& s : shapes) {
      const std::string folder = to_string(s.category);
      manifest["shapes"].push_back({{"name", s.name},
                                    {"category", folder},
                                    {"file", folder + "/" + s.name + ".xml"},
                                    {"labels", folder + "/" + s.name + ".labels"},
                                    {"parts", s.shape.graph.part_count()},
                                    {"turned", s.shape.turned}});
    }
  storage::write_file_atomically(dir / "collection.json", manifest.dump(1) + "\n");
}

// Writes one shape: meshes, then the XML that references them, then its labels.
void write_shape_files(const fs::path& dir, CollectionShape& s) {
  const fs::path folder = dir / to_string(s.category);
  StructureGraph& graph = s.shape.graph;
  for (Part& part : graph.parts) {
    part.mesh_path = "meshes/" + s.name + "/" + part.name + ".obj";
    storage::write_obj(*part.mesh, folder / part.mesh_path);
  }
  const fs::path xml = folder / (s.name + ".xml");
  storage::write_shape(graph, xml);
  storage::write_labels(s.shape.labels, graph, storage::labels_path_for(xml));
}

void print_table(const fs::path& dir, const CollectionSpec& spec, const std::vector<CategorySummary>& summary, std::size_t total,
                 double seconds) {
  std::cout << fmt::format("collection {}: {} shapes ({} categor{} x {}, seed {}, {}, {}) in {:.2f} s\n\n", dir.string(), total,
                           spec.categories.size(), spec.categories.size() == 1 ? "y" : "ies", spec.count, spec.seed,
                           spec.shape.exact ? "exact" : "1 mm noise", spec.shape.random_turns ? "random 180° turns" : "no turns",
                           seconds);
  std::cout << fmt::format("{:<11} {:>6} {:>16} {:>9} {:>11} {:>9} {:>12} {:>7}\n", "category", "shapes", "parts min/med/max",
                           "contacts", "reflection", "rotation", "translation", "turned");
  for (const CategorySummary& c : summary)
    std::cout << fmt::format("{:<11} {:>6} {:>16} {:>9} {:>11} {:>9} {:>12} {:>7}\n", to_string(c.category), c.shapes,
                             fmt::format("{}/{}/{}", c.parts_min, c.parts_median, c.parts_max), c.contacts, c.reflection_groups,
                             c.rotation_groups, c.translation_groups, c.turned);
}

int run_generate(const GenerateOptions& options, const GlobalOptions& global) {
  const auto start = std::chrono::steady_clock::now();
  const CollectionSpec spec = spec_of(options);
  const fs::path dir = options.out;
  const nlohmann::ordered_json manifest = spec_json(spec);
  check_destination(dir, manifest, options.force);
  std::vector<CollectionShape> shapes = generate_collection(spec);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw CannotCreate(dir.string() + ": cannot create the folder (" + ec.message() + ")");
  // The manifest comes first (complete: false), so an interrupted run is recognised and can be
  // rerun with the same options; it is completed, with the shape list, last.
  write_manifest(dir, manifest, shapes, false);
  for (CollectionShape& s : shapes) write_shape_files(dir, s);
  write_manifest(dir, manifest, shapes, true);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::vector<CategorySummary> summary = summarize_collection(shapes);
  if (global.json) {
    nlohmann::ordered_json out;
    out["out"] = dir.string();
    out["collection"] = manifest;
    out["shapes"] = shapes.size();
    out["categories"] = nlohmann::ordered_json::array();
    for (const CategorySummary& c : summary)
      out["categories"].push_back(
          {{"category", to_string(c.category)},
           {"shapes", c.shapes},
           {"parts", {{"min", c.parts_min}, {"median", c.parts_median}, {"max", c.parts_max}}},
           {"contacts", c.contacts},
           {"groups",
            {{"reflection", c.reflection_groups}, {"rotation", c.rotation_groups}, {"translation", c.translation_groups}}},
           {"turned", c.turned}});
    out["seconds"] = seconds;
    std::cout << out.dump(2) << "\n";
  } else {
    print_table(dir, spec, summary, shapes.size(), seconds);
  }
  return 0;
}

}  // namespace

void add_generate_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto options = std::make_shared<GenerateOptions>();
  CLI::App* cmd = app.add_subcommand("generate", "Write a procedural benchmark collection (graphs, meshes, ground-truth labels)");
  cmd->add_option("--category", options->category, "chair, table, bed, velocipede, airplane or all")
      ->check(CLI::IsMember({"chair", "table", "bed", "velocipede", "airplane", "all"}))
      ->capture_default_str();
  cmd->add_option("--count", options->count, "Shapes per category")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", options->seed, "Run seed; shape i depends only on (seed, category, i)")->capture_default_str();
  cmd->add_flag("--exact", options->exact, "No 1 mm realism noise: exactly planar sheets and straight curves");
  cmd->add_flag("--no-turns", options->no_turns, "No random 180° turns about z");
  cmd->add_flag("--force", options->force, "Write into a non-empty folder that holds something else");
  cmd->add_option("--out", options->out, "Output folder (created; must be empty or hold a collection of the same spec)")
      ->required();
  cmd->footer(examples({"topomorph generate --category all --count 15 --seed 2026 --out bench",
                        "topomorph --json generate --category chair --count 30 --exact --no-turns --out chairs"}));
  cmd->callback([options, &global, &action] { action = [options, &global] { return run_generate(*options, global); }; });
}

}  // namespace topomorph::engine
