// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph bench analyze` — time and peak memory of every collection analysis at
// n = 2,000 (issue 12) on the synthetic scale workload, each step in a fresh process run twice, and
// with --store the whole `analyze` on a store of that workload.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/cli/analysis_scale.h"
#include "engine/cli/command.h"

namespace topomorph::engine {
namespace fs = std::filesystem;
namespace {

struct BenchAnalyzeFlags {
  AnalysisScaleOptions scale;
  std::string work;
};

int run_bench_analyze(const BenchAnalyzeFlags& flags, const GlobalOptions& global) {
  AnalysisScaleOptions o = flags.scale;
  char pattern[] = "/tmp/topomorph-bench-analyze-XXXXXX";
  const bool scratch = flags.work.empty() && o.store;
  if (o.store) o.work = scratch ? fs::path(::mkdtemp(pattern)) : fs::path(flags.work);
  if (!global.json) std::cout << scale_table_header(o) << std::flush;
  const auto steps = run_analysis_scale(o, [&](const ScaleStep& s) {
    if (!global.json) std::cout << scale_table_line(s) << std::flush;
  });
  if (scratch) fs::remove_all(o.work);
  if (global.json) {
    nlohmann::json j{{"shapes", o.shapes}, {"seed", o.seed}, {"steps", nlohmann::json::array()}};
    for (const ScaleStep& s : steps)
      j["steps"].push_back({{"step", s.name},
                            {"seconds", s.seconds},
                            {"input_seconds", s.input_seconds},
                            {"peak_mib", s.peak_mib},
                            {"digest", fmt::format("{:016x}", s.digest)},
                            {"repeatable", s.repeatable},
                            {"result", s.note}});
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "(input (s): building the synthetic matrix, or streaming every pair into the part graph; peak MiB includes the "
                 "input)\n";
  }
  for (const ScaleStep& s : steps)
    if (!s.repeatable) return 1;
  return 0;
}

}  // namespace

void add_bench_analyze_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action) {
  auto f = std::make_shared<BenchAnalyzeFlags>();
  CLI::App* cmd = bench.add_subcommand(
      "analyze",
      "Collection analyses at scale: time and peak memory of medoids, k-medoids, MDS, clusters, bridges, part clustering");
  cmd->add_option("--shapes", f->scale.shapes, "Shapes of the synthetic workload")
      ->check(CLI::Range(3, 100000))
      ->capture_default_str();
  cmd->add_option("--seed", f->scale.seed, "Seed of the workload")->capture_default_str();
  cmd->add_option("--inflation", f->scale.mcl.inflation, "Markov clustering inflation")->check(CLI::Range(1.0001, 100.0));
  cmd->add_option("--links-per-part", f->scale.links_per_part, "Strongest links kept per part")->check(CLI::Range(1, 100000));
  cmd->add_flag("--parts-only", f->scale.parts_only, "Only the part clustering step");
  cmd->add_flag("--store", f->scale.store, "Also write a store of the workload and time `topomorph analyze` on it end to end");
  cmd->add_option("--work", f->work, "Keep the workload store in this folder (default: a removed temporary folder)");
  cmd->footer(examples({"topomorph bench analyze", "topomorph bench analyze --shapes 10000 --parts-only",
                        "topomorph bench analyze --store --work /tmp/scale"}));
  cmd->callback([f, &global, &action] { action = [f, &global] { return run_bench_analyze(*f, global); }; });
}

}  // namespace topomorph::engine
