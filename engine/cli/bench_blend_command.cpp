// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph bench blend` — blending plausibility (per category, pooled, per path) and
// speed (filtered paths/s, 1 vs 2 threads) on a generated benchmark (engine/cli/blend_bench.h).
#include <CLI/CLI.hpp>
#include <iostream>

#include "engine/cli/blend_bench.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"

namespace topomorph::engine {

void add_bench_blend_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<BlendBenchOptions>();
  CLI::App* cmd = bench.add_subcommand("blend", "Blending plausibility and speed on a generated benchmark");
  cmd->add_option("--count", o->count, "Shapes per category")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->seed, "Generator seed (also the paths' run seed)");
  cmd->add_option("--category", o->category, "Only this category");
  cmd->add_option("--nearest", o->nearest, "Each shape blends with its N GeoTopo-nearest shapes of its category");
  cmd->add_option("--paths", o->paths, "Paths per pair")->check(CLI::PositiveNumber);
  cmd->add_option("--inbetweens", o->inbetweens, "In-betweens b* per path")->check(CLI::PositiveNumber);
  cmd->add_option("--touch", o->quality.touch, "Detached: parts touch within this fraction of l");
  cmd->add_option("--worst", o->worst, "List the N worst paths");
  cmd->add_flag("--exact", o->exact, "Noise-free generated shapes");
  cmd->add_flag_callback(
      "--no-speed", [o] { o->measure_speed = false; }, "Plausibility only");
  cmd->add_flag_callback(
      "--speed-only", [o] { o->measure_quality = false; }, "Speed only");
  cmd->footer(examples({"topomorph bench blend", "topomorph bench blend --seed 7 --no-speed",
                        "topomorph bench blend --category chair --worst 5"}));
  cmd->callback([o, &global, &action] {
    action = [o, &global] {
      nlohmann::json j;
      const std::string text = run_blend_bench(*o, j);
      std::cout << (global.json ? j.dump(2) + "\n" : text);
      return kExitOk;
    };
  });
}

}  // namespace topomorph::engine
