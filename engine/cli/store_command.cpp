// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph store info|check|nearest RESULTS` — what a result store holds, whether it is
// consistent, and each shape's nearest neighbours.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>

#include "core/collection/collection_distance.h"
#include "core/collection/nearest_shapes.h"
#include "core/common/errors.h"
#include "engine/cli/analysis_run.h"
#include "engine/cli/command.h"
#include "engine/cli/store_distances.h"
#include "storage/result_schema.h"
#include "storage/run_parameters.h"
#include "storage/store_check.h"
#include "storage/store_info.h"
#include "storage/store_reader.h"
#include "workers/correspondence_parameters.h"

namespace topomorph::engine {
namespace {

struct StoreOptions {
  std::string dir;
  std::size_t k = 3;
  std::vector<std::string> shapes;
  std::string distance = "covered";
  double uncovered_weight = CollectionDistanceOptions{}.uncovered_weight;
};

/// The analysis parameter lines that are not this topomorph's defaults for the same analyses and k.
std::vector<std::string> non_default_analysis_parameters(const storage::AnalysisManifest& a) {
  std::size_t k = 0;
  for (const std::string& line : storage::parameter_lines(a.parameters))
    if (line.starts_with("k_medoids.k=")) k = std::stoul(line.substr(12));
  const auto d = storage::parameter_lines(describe_analysis_parameters(AnalysisRunOptions{}, k, a.analyses));
  std::vector<std::string> out;
  for (const std::string& line : storage::parameter_lines(a.parameters))
    if (std::find(d.begin(), d.end(), line) == d.end()) out.push_back(line);
  return out;
}

/// The store's parameter lines that are not this topomorph's defaults for its method and seed.
std::vector<std::string> non_default_parameters(const storage::AllPairsManifest& m) {
  workers::CorrespondenceParameters defaults;
  defaults.seed = m.seed;
  try {
    defaults.method = workers::parse_match_method(m.method);
  } catch (const InvalidInput&) {
    return storage::parameter_lines(m.parameters);
  }
  const auto d = storage::parameter_lines(workers::describe_parameters(defaults));
  std::vector<std::string> out;
  for (const std::string& line : storage::parameter_lines(m.parameters))
    if (std::find(d.begin(), d.end(), line) == d.end()) out.push_back(line);
  return out;
}

int run_info(const StoreOptions& o, const GlobalOptions& global) {
  const storage::StoreInfo info = storage::read_store_info(o.dir);
  const auto& m = info.manifest;
  if (global.json) {
    nlohmann::json j{{"store", o.dir},
                     {"schema_version", storage::schema::kVersion},
                     {"collection_fingerprint", info.fingerprint},
                     {"method", m.method},
                     {"seed", m.seed},
                     {"shapes", m.shapes.size()},
                     {"skipped", m.skipped.size()},
                     {"pairs_total", info.pair_total},
                     {"pairs_committed", info.pairs_committed},
                     {"pairs_failed", info.pairs_failed},
                     {"batches", info.batches},
                     {"has_results", info.has_results},
                     {"results_pairs", info.results_pairs},
                     {"complete", info.has_results && info.results_pairs == info.pair_total},
                     {"results_problem", info.results_problem},
                     {"lost_batches", info.lost_batches}};
    // The manifest's canonical "key=value" lines; null for a store made before they were recorded.
    j["parameters"] = m.parameters.empty() ? nlohmann::json(nullptr) : nlohmann::json(storage::parameter_lines(m.parameters));
    if (info.timing)
      j["timing"] = {{"wall_seconds", info.timing->wall_seconds},
                     {"ranks", info.timing->ranks},
                     {"threads_per_rank", info.timing->threads_per_rank}};
    for (const auto& s : m.skipped) j["skipped_files"].push_back({{"path", s.path}, {"reason", s.reason}});
    if (info.analysis) {
      const auto& a = *info.analysis;
      j["analysis"] = {{"analyses", a.analyses},
                       {"distance", a.distance},
                       {"parameters", storage::parameter_lines(a.parameters)},
                       {"source_pairs", a.source_pairs},
                       {"stale", info.analysis_stale},
                       {"categories", a.category_source},
                       {"part_labels", a.has_part_labels},
                       {"topomorph_version", a.tool_version}};
    } else {
      j["analysis"] = nullptr;
    }
    if (!info.analysis_problem.empty()) j["analysis_problem"] = info.analysis_problem;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  const double pct =
      info.pair_total > 0 ? 100.0 * static_cast<double>(info.pairs_committed) / static_cast<double>(info.pair_total) : 100.0;
  std::cout << fmt::format("store {} (schema v{}, topomorph {})\n", o.dir, storage::schema::kVersion, m.tool_version);
  std::cout << fmt::format("  collection: {} shapes, fingerprint {}; method {}, seed {}\n", m.shapes.size(), info.fingerprint,
                           m.method, m.seed);
  if (m.parameters.empty()) {
    std::cout << "  parameters: not recorded (store made before topomorph recorded them; it cannot be resumed)\n";
  } else {
    std::string changed;
    for (const std::string& line : non_default_parameters(m)) changed += " " + line;
    std::cout << (changed.empty() ? std::string("  parameters: this topomorph's defaults\n")
                                  : "  parameters: this topomorph's defaults except" + changed + "\n");
  }
  std::cout << fmt::format("  committed: {} of {} pairs ({:.1f}%) in {} batches; {} failed\n", info.pairs_committed,
                           info.pair_total, pct, info.batches, info.pairs_failed);
  if (info.has_results)
    std::cout << fmt::format("  results.h5: {} pairs{}\n", info.results_pairs,
                             info.results_pairs == info.pair_total        ? " (complete)"
                             : info.results_pairs == info.pairs_committed ? " (partial)"
                                                                          : " (stale: run allpairs --resume to consolidate)");
  else
    std::cout << fmt::format("  results.h5: not served: {} (run allpairs --resume to finish)\n", info.results_problem);
  for (const auto& lost : info.lost_batches)
    std::cout << fmt::format("  damaged batch: {} (allpairs --resume recomputes its pairs)\n", lost);
  if (info.timing)
    std::cout << fmt::format("  last run: {:.2f} s wall on {} rank(s) × {} thread(s)\n", info.timing->wall_seconds,
                             info.timing->ranks, info.timing->threads_per_rank);
  for (const auto& s : m.skipped) std::cout << fmt::format("  skipped: {} ({})\n", s.path, s.reason);
  if (info.analysis) {
    const auto& a = *info.analysis;
    std::string names;
    for (const std::string& x : a.analyses) names += (names.empty() ? "" : ", ") + x;
    std::cout << fmt::format("  analysis: {}; distance {}; from {} pairs{}\n", names, a.distance, a.source_pairs,
                             info.analysis_stale ? " (stale: the store has changed since; rerun `topomorph analyze`)" : "");
    std::string changed;
    for (const std::string& line : non_default_analysis_parameters(a)) changed += " " + line;
    std::string k;
    for (const std::string& line : storage::parameter_lines(a.parameters))
      if (line.starts_with("k_medoids.k=")) k = line.substr(12);
    std::cout << (changed.empty()
                      ? fmt::format("    parameters: this topomorph's defaults (k-medoids k = {})\n", k)
                      : fmt::format("    parameters: this topomorph's defaults (k-medoids k = {}) except{}\n", k, changed));
  } else if (!info.analysis_problem.empty()) {
    std::cout << fmt::format("  analysis: not served: {}\n", info.analysis_problem);
  } else {
    std::cout << "  analysis: none (`topomorph analyze` computes it)\n";
  }
  return 0;
}

int run_check(const StoreOptions& o, const GlobalOptions& global) {
  const storage::StoreCheck check = storage::check_store(o.dir);
  if (global.json) {
    std::cout << nlohmann::json{{"store", o.dir},
                                {"ok", check.problems.empty()},
                                {"problems", check.problems},
                                {"notes", check.notes},
                                {"pairs_checked", check.pairs_checked},
                                {"batches_checked", check.batches_checked},
                                {"analysis_checked", check.analysis_checked}}
                     .dump(2)
              << "\n";
  } else {
    for (const auto& p : check.problems) std::cout << "problem: " << p << "\n";
    for (const auto& n : check.notes) std::cout << "note: " << n << "\n";
    std::cout << fmt::format("{}: {} ({} pairs in {} batches checked{})\n", o.dir,
                             check.problems.empty() ? "consistent" : "INCONSISTENT", check.pairs_checked, check.batches_checked,
                             check.analysis_checked ? ", and the analysis" : "");
  }
  return check.problems.empty() ? 0 : 1;
}

int run_nearest(const StoreOptions& o, const GlobalOptions& global) {
  const auto reader = storage::StoreReader::open(o.dir);
  const auto& shapes = reader->manifest().shapes;
  std::vector<std::uint32_t> which;
  for (const std::string& name : o.shapes) which.push_back(reader->shape_id(name));
  if (which.empty())
    for (std::uint32_t i = 0; i < reader->shape_count(); ++i) which.push_back(i);
  // energy is the store's own distance; the others are computed from each pair's stored energies
  // and correspondence (the same values `topomorph analyze` stores).
  const CollectionDistanceOptions distance{.kind = *parse_collection_distance(o.distance),
                                           .uncovered_weight = o.uncovered_weight};
  std::optional<StoreDistances> inputs;
  if (distance.kind != CollectionDistance::Energy) inputs.emplace(reader->manifest(), CoverageRule::Balanced);
  nlohmann::json out = nlohmann::json::array();
  for (std::uint32_t i : which) {
    const auto nearest = nearest_shapes(inputs ? inputs->row(*reader, i, distance) : reader->distance_row(i), i, o.k);
    if (global.json) {
      nlohmann::json row{{"shape", shapes[i].name}, {"nearest", nlohmann::json::array()}};
      for (const Neighbour& nb : nearest) row["nearest"].push_back({{"shape", shapes[nb.shape].name}, {"distance", nb.distance}});
      out.push_back(row);
    } else {
      std::string line = fmt::format("{:<24}", shapes[i].name);
      for (const Neighbour& nb : nearest) line += fmt::format("  {} ({:.4f})", shapes[nb.shape].name, nb.distance);
      std::cout << line << "\n";
    }
  }
  if (global.json) std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

void add_store_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  CLI::App* store = app.add_subcommand("store", "Inspect an all-pairs result store");
  store->require_subcommand(1);
  auto o = std::make_shared<StoreOptions>();

  CLI::App* info = store->add_subcommand("info", "What a store holds and how complete it is");
  info->add_option("results", o->dir, "Result store folder (allpairs --out)")->required();
  info->footer(examples({"topomorph store info chairs.results", "topomorph --json store info chairs.results"}));
  info->callback([o, &global, &action] { action = [o, &global] { return run_info(*o, global); }; });

  CLI::App* check = store->add_subcommand("check", "Verify a store: exit 0 consistent, 1 problems found (each printed)");
  check->add_option("results", o->dir, "Result store folder")->required();
  check->footer(examples({"topomorph store check chairs.results"}));
  check->callback([o, &global, &action] { action = [o, &global] { return run_check(*o, global); }; });

  CLI::App* nearest = store->add_subcommand("nearest", "Each shape's nearest neighbours by a collection distance");
  nearest->add_option("results", o->dir, "Result store folder")->required();
  nearest->add_option("shapes", o->shapes, "Shape names (default: every shape)");
  nearest->add_option("-k", o->k, "Neighbours per shape")->check(CLI::PositiveNumber);
  nearest
      ->add_option(
          "--distance", o->distance,
          "covered (mean directed energy + λ × mean uncovered share), mean-energy, or energy (the thesis' stored distance)")
      ->check(CLI::IsMember({"energy", "mean-energy", "covered"}))
      ->capture_default_str();
  nearest->add_option("--uncovered-weight", o->uncovered_weight, "λ of the covered distance")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  nearest->footer(examples({"topomorph store nearest chairs.results chair_01 -k 5",
                            "topomorph store nearest chairs.results chair_01 --distance energy"}));
  nearest->callback([o, &global, &action] { action = [o, &global] { return run_nearest(*o, global); }; });
}

}  // namespace topomorph::engine
