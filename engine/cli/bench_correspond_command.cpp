// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph bench correspond DIR` — GeoTopo speed on a labelled collection: every ordered
// pair within each category on one thread (both directions × turn trials, shapes prepared once),
// per-pair time percentiles, energy evaluations per second, peak memory; optionally the same with
// the full-recompute energy oracle for the incremental-vs-full ratio.
#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/geotopo/correspond.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "engine/cli/geotopo_flags.h"
#include "storage/labelled_collection.h"

namespace topomorph::engine {
namespace {

struct BenchCorrespondOptions {
  std::string collection;
  bool full_energy = false;     ///< also time the searches with the full-recompute oracle
  std::size_t limit_pairs = 0;  ///< 0 = every ordered pair within each category
  GeoTopoOptions geotopo;       ///< the GeoTopo flags
};

struct Timing {
  std::vector<double> millis;
  std::size_t evaluations = 0;
  double seconds = 0.0;
  double energy_sum = 0.0;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

Timing time_pairs(const std::vector<storage::LabelledShape>& shapes, const std::vector<PreparedShape>& prepared,
                  const GeoTopoOptions& options, std::size_t limit_pairs) {
  Timing t;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j) {
      if (i == j || shapes[i].category != shapes[j].category) continue;
      if (limit_pairs > 0 && t.millis.size() >= limit_pairs) return t;
      const auto start = std::chrono::steady_clock::now();
      const GeoTopoResult r = correspond(prepared[i], prepared[j], options);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      t.millis.push_back(1e3 * s);
      t.seconds += s;
      t.evaluations += r.trace.energy_evaluations;
      t.energy_sum += r.energy;
    }
  return t;
}

int run(const BenchCorrespondOptions& o, const GlobalOptions& global) {
  const auto shapes = storage::read_labelled_collection(
      o.collection, {.load_meshes = true, .require_meshes = false, .allow_outside_meshes = global.allow_outside_meshes});
  GeoTopoOptions options = o.geotopo;
  options.keep_deformed = false;
  const auto prep_start = std::chrono::steady_clock::now();
  std::vector<PreparedShape> prepared;
  prepared.reserve(shapes.size());
  for (const auto& s : shapes) prepared.emplace_back(s.graph, options);
  const double prep_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - prep_start).count();
  const Timing inc = time_pairs(shapes, prepared, options, o.limit_pairs);
  Timing full;
  if (o.full_energy) {
    GeoTopoOptions f = options;
    f.incremental_energy = false;
    full = time_pairs(shapes, prepared, f, o.limit_pairs);
  }
  const double rate = inc.seconds > 0 ? static_cast<double>(inc.evaluations) / inc.seconds : 0.0;
  const double full_rate = full.seconds > 0 ? static_cast<double>(full.evaluations) / full.seconds : 0.0;
  const double memory = peak_rss_mb();
  if (global.json) {
    nlohmann::ordered_json j{{"collection", o.collection},
                             {"shapes", shapes.size()},
                             {"pairs", inc.millis.size()},
                             {"prepare_ms_per_shape", shapes.empty() ? 0.0 : prep_ms / static_cast<double>(shapes.size())},
                             {"ms_per_pair",
                              {{"p50", percentile(inc.millis, 0.5)},
                               {"p90", percentile(inc.millis, 0.9)},
                               {"p99", percentile(inc.millis, 0.99)},
                               {"max", percentile(inc.millis, 1.0)}}},
                             {"energy_evaluations", inc.evaluations},
                             {"evaluations_per_second", rate},
                             {"peak_rss_mb", memory}};
    if (o.full_energy) {
      j["full_energy"] = {{"ms_per_pair_p50", percentile(full.millis, 0.5)},
                          {"evaluations_per_second", full_rate},
                          {"speedup_of_incremental", full.seconds > 0 && inc.seconds > 0 ? full.seconds / inc.seconds : 0.0}};
    }
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format(
      "GeoTopo on {}: {} shapes ({:.2f} ms to prepare each), {} ordered pairs within categories, one thread\n", o.collection,
      shapes.size(), shapes.empty() ? 0.0 : prep_ms / static_cast<double>(shapes.size()), inc.millis.size());
  std::cout << fmt::format(
      "per pair (both directions × turn trials): p50 {:.2f} ms, p90 {:.2f} ms, p99 {:.2f} ms, max {:.2f} ms\n",
      percentile(inc.millis, 0.5), percentile(inc.millis, 0.9), percentile(inc.millis, 0.99), percentile(inc.millis, 1.0));
  std::cout << fmt::format("energy evaluations: {} ({:.0f} per second, incremental)\n", inc.evaluations, rate);
  if (o.full_energy)
    std::cout << fmt::format(
        "full-recompute oracle: p50 {:.2f} ms per pair, {:.0f} evaluations per second; incremental is {:.1f}× faster\n",
        percentile(full.millis, 0.5), full_rate, full.seconds > 0 && inc.seconds > 0 ? full.seconds / inc.seconds : 0.0);
  std::cout << fmt::format("peak memory: {:.1f} MB\n", memory);
  return kExitOk;
}

}  // namespace

void add_bench_correspond_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<BenchCorrespondOptions>();
  CLI::App* cmd =
      bench.add_subcommand("correspond", "GeoTopo speed on a collection: per-pair time percentiles, evaluations/s, peak memory");
  cmd->add_option("--collection", o->collection, "Labelled collection DIR/<category>/<name>.xml (topomorph generate)")
      ->required();
  cmd->add_flag("--full-energy", o->full_energy, "Also run with the full-recompute energy oracle and print the speed ratio");
  cmd->add_option("--limit-pairs", o->limit_pairs, "Only the first N ordered pairs within the categories (0 = all)");
  // This command's own --full-energy times both energies, so the shared one is left out.
  add_geotopo_flags(cmd, o->geotopo, {.full_energy = false});
  cmd->footer(examples({"topomorph generate --out bench && topomorph bench correspond --collection bench",
                        "topomorph --json bench correspond --collection bench --full-energy --limit-pairs 40"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return run(*o, global); }; });
}

}  // namespace topomorph::engine
