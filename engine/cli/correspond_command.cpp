// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph correspond` — the part correspondence of one shape pair, or of every
// ordered pair within each category of a labelled collection (one JSON file per pair).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "core/common/errors.h"
#include "core/geotopo/correspond.h"
#include "engine/cli/command.h"
#include "engine/cli/correspondence_runs.h"
#include "engine/cli/exit_codes.h"
#include "engine/cli/geotopo_flags.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

struct CorrespondOptions {
  std::string method = "geotopo";
  std::vector<std::string> shapes;  ///< SRC TGT (pair mode)
  std::string collection;           ///< DIR (collection mode)
  std::string out;                  ///< PREDDIR (collection mode)
  std::size_t threads = 0;
  std::optional<double> threshold;
  std::optional<double> tolerance;
  bool same_kind = false;
  std::string deformed;    ///< GeoTopo pair mode: write the winning search's deformed source here
  GeoTopoOptions geotopo;  ///< the GeoTopo flags
};

/// GeoTopo's members after the contract ones: both directed energies, the winning direction, the
/// winner's terms (thesis Eq. 3.1: Ed, Ec, Es).
/// With --one-direction the backward search never runs: no backward energy is reported (null).
storage::CorrespondenceDocument with_method_fields(storage::CorrespondenceDocument d, const workers::CorrespondenceRecord& r,
                                                   bool both_directions) {
  if (r.method != workers::MatchMethod::GeoTopo || !r.ok) return d;
  d.extra.emplace_back("energy_forward", nlohmann::json(r.energy_forward).dump());
  d.extra.emplace_back("energy_backward", both_directions ? nlohmann::json(r.energy_backward).dump() : "null");
  d.extra.emplace_back("direction", nlohmann::json(r.reversed ? "backward" : "forward").dump());
  d.extra.emplace_back("energy_terms",
                       nlohmann::ordered_json{
                           {"deformation", r.terms.deformation}, {"connectivity", r.terms.connectivity}, {"split", r.terms.split}}
                           .dump());
  return d;
}

workers::CorrespondenceParameters parameters_from(const CorrespondOptions& o) {
  workers::CorrespondenceParameters p = method_parameters(o.method, o.geotopo);
  if (o.threshold) p.baseline.similarity_threshold = *o.threshold;
  if (o.tolerance) p.baseline.tolerance = *o.tolerance;
  p.baseline.require_same_kind = o.same_kind;
  return p;
}

/// Meshes feed GeoTopo's solidity term; the baseline reads control points only.
storage::ReadShapeOptions read_options(const workers::CorrespondenceParameters& p, const GlobalOptions& global) {
  return {.load_meshes = p.method == workers::MatchMethod::GeoTopo, .allow_outside_meshes = global.allow_outside_meshes};
}

void print_pair(const storage::CorrespondenceDocument& d) {
  std::cout << fmt::format(
      "{}: {} → {}\nenergy {:.4f}, {} pairs, {} unmatched source parts, {} unmatched target parts, {:.3f} s\n\n", d.method,
      d.source, d.target, d.energy, d.pairs.size(), d.unmatched_source.size(), d.unmatched_target.size(), d.seconds);
  std::cout << fmt::format("{:<24} {}\n", "source part", "target part");
  for (const auto& [s, t] : d.pairs) std::cout << fmt::format("{:<24} {}\n", s, t);
  const auto list = [](const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : " ") + n;
    return out.empty() ? std::string("-") : out;
  };
  std::cout << "\nunmatched source: " << list(d.unmatched_source) << "\nunmatched target: " << list(d.unmatched_target) << "\n";
}

int run_pair(const CorrespondOptions& o, const GlobalOptions& global) {
  const auto parameters = parameters_from(o);
  const StructureGraph source = storage::read_shape(o.shapes[0], read_options(parameters, global));
  const StructureGraph target = storage::read_shape(o.shapes[1], read_options(parameters, global));
  const auto record = workers::run_correspondence_task({TaskId(0), ShapeId(0), ShapeId(1)}, source, target, parameters);
  if (!record.ok) throw std::runtime_error(record.error);
  const bool both = parameters.geotopo.both_directions;
  const auto document = with_method_fields(to_document(record, source, target), record, both);
  if (!o.deformed.empty()) {
    // The record carries no geometry: run the (deterministic) search once more for the deformed
    // graph. When the backward search won, its deformed graph is the target's; the source's comes
    // from the forward search alone (the same search the forward energy reports).
    GeoTopoOptions forward = parameters.geotopo;
    if (record.reversed) {
      forward.both_directions = false;
      spdlog::info("--deformed: the backward search won; writing the forward search's deformed source (energy {:.4f})",
                   record.energy_forward);
    }
    const GeoTopoResult result = correspond(source, target, forward);
    TOPOMORPH_CHECK(!result.reversed, "a forward-only search cannot be reversed");
    storage::write_shape(result.deformed, o.deformed);
  }
  if (global.json)
    std::cout << storage::format_correspondence_json(document);
  else
    print_pair(document);
  if (!global.json && record.method == workers::MatchMethod::GeoTopo)
    std::cout << fmt::format(
        "energy forward {:.4f}, backward {}, direction {}; terms Ed {:.4f}, Ec {:.4f}, Es {:.4f}\n", record.energy_forward,
        both ? fmt::format("{:.4f}", record.energy_backward) : std::string("not searched (--one-direction)"),
        record.reversed ? "backward" : "forward", record.terms.deformation, record.terms.connectivity, record.terms.split);
  return kExitOk;
}

int run_collection(const CorrespondOptions& o, const GlobalOptions& global) {
  const auto start = std::chrono::steady_clock::now();
  const auto parameters = parameters_from(o);
  const auto shapes = storage::read_labelled_collection(o.collection, read_options(parameters, global));
  const auto tasks = pairs_within_categories(shapes);
  spdlog::info("correspond: {} shapes, {} ordered pairs within categories, method {}", shapes.size(), tasks.size(), o.method);
  const auto records = run_tasks(shapes, tasks, parameters, o.threads);
  std::size_t failed = 0;
  const std::string* first_error = nullptr;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const auto& s = shapes[tasks[k].source.index()];
    const auto& t = shapes[tasks[k].target.index()];
    if (!records[k].ok) {
      ++failed;
      if (first_error == nullptr) first_error = &records[k].error;
    }
    storage::write_correspondence_json(
        with_method_fields(to_document(records[k], s.graph, t.graph), records[k], parameters.geotopo.both_directions),
        prediction_path(o.out, s, t));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (global.json)
    std::cout << nlohmann::ordered_json{{"method", o.method},      {"collection", o.collection}, {"out", o.out},
                                        {"shapes", shapes.size()}, {"pairs", tasks.size()},      {"failed", failed},
                                        {"seconds", seconds}}
                     .dump(2)
              << "\n";
  else
    std::cout << fmt::format("{}: wrote {} predictions ({} failed) for {} shapes to {} in {:.1f} s\n", o.method, tasks.size(),
                             failed, shapes.size(), o.out, seconds);
  if (failed > 0) {
    spdlog::error("{} of {} pairs failed (stored with their error); first: {}", failed, tasks.size(), *first_error);
    return kExitSoftware;
  }
  return kExitOk;
}

}  // namespace

void add_correspond_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<CorrespondOptions>();
  CLI::App* cmd = app.add_subcommand(
      "correspond", "Part correspondence of a shape pair, or of every ordered pair within each category of a collection");
  cmd->add_option("shapes", o->shapes, "SRC TGT shape files (.xml or .json)")->expected(0, 2);
  cmd->add_option("--method", o->method, "Matcher: geotopo or baseline (thesis §4.4.2)")
      ->check(CLI::IsMember({"geotopo", "baseline"}))
      ->capture_default_str();
  cmd->add_option("--collection", o->collection,
                  "Labelled collection DIR/<category>/<name>.xml: match all ordered pairs within each category");
  cmd->add_option("--out", o->out, "Collection mode: folder for the predictions, PREDDIR/<category>/<source>__<target>.json");
  cmd->add_option("--threads", o->threads, "Collection mode: worker threads (0 = all cores)")->check(thread_count());
  cmd->add_option("--threshold", o->threshold, "Baseline: similarity threshold on max-normalized Hausdorff costs (default 0.5)")
      ->check(finite_in(0.0, 1.0));
  cmd->add_option("--tolerance", o->tolerance, "Baseline: 1→many tolerance around the chosen cost (default 0.04)")
      ->check(finite_in(0.0, 1.0));
  cmd->add_flag("--same-kind", o->same_kind, "Baseline: pair curves only with curves and sheets only with sheets");
  cmd->add_option("--deformed", o->deformed, "GeoTopo pair mode: write the deformed source graph (.xml or .json) to OUT");
  add_geotopo_flags(cmd, o->geotopo);
  cmd->footer(
      examples({"topomorph --json correspond --method baseline ../shared/data/topoblend-CB1_CB2/Source/SimpleChair1.xml "
                "../shared/data/topoblend-CB1_CB2/Target/shortChair01.xml",
                "topomorph correspond --method baseline --collection bench --out bench-pred",
                "topomorph --json correspond --no-symmetry --cover-distance 0 SRC.xml TGT.xml"}));
  cmd->callback([o, &global, &action] {
    const bool collection = !o->collection.empty();
    if (collection && (!o->shapes.empty() || o->out.empty()))
      throw CLI::ValidationError("correspond", "--collection DIR takes --out PREDDIR and no SRC TGT");
    if (!collection && o->shapes.size() != 2)
      throw CLI::ValidationError("correspond", "expected SRC TGT (or --collection DIR --out PREDDIR)");
    if (!collection && !o->out.empty()) throw CLI::ValidationError("correspond", "--out only applies with --collection");
    if (!o->deformed.empty() && o->method != "geotopo")
      throw CLI::ValidationError("--deformed", "writes GeoTopo's deformed source; --method " + o->method + " deforms nothing");
    if (!o->deformed.empty() && collection)
      throw CLI::ValidationError("--deformed", "applies to a pair (SRC TGT), not --collection");
    const bool baseline_flags = o->threshold || o->tolerance || o->same_kind;
    if (baseline_flags && o->method != "baseline")
      throw CLI::ValidationError("correspond", "--threshold, --tolerance and --same-kind apply to --method baseline");
    action = [o, &global, collection] { return collection ? run_collection(*o, global) : run_pair(*o, global); };
  });
}

}  // namespace topomorph::engine
