// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the command-line entry point — parse, run one subcommand, map the outcome to an exit code.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "engine/cli/version.h"
#include "engine/service/service_commands.h"

namespace {

void configure_logging(const std::string& level) {
  // Data goes to stdout; every log line goes to stderr, so `--json` output stays parseable.
  auto logger = spdlog::stderr_color_mt("topomorph");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace topomorph::engine;
  CLI::App app{"topomorph: topology-varying correspondence and blending of man-made 3D shapes"};
  app.require_subcommand(1);
  // Rules every subcommand inherits (CLI11 copies both into subcommands created after this):
  // global flags (--json, --log-level, ...) are accepted anywhere on the line, and every help
  // shows each option's default.
  app.fallthrough();
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", version_text());
  GlobalOptions global;
  app.add_flag("--json", global.json, "Machine-readable output on stdout (logs stay on stderr)");
  app.add_option("--log-level", global.log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_flag("--allow-outside-meshes", global.allow_outside_meshes,
               "Read meshes that shape files reference outside their own folder tree (refused by default)");

  CommandAction action;
  add_info_command(app, global, action);
  add_validate_command(app, global, action);
  add_convert_command(app, global, action);
  add_transfer_command(app, global, action);
  add_mesh_command(app, global, action);
  add_generate_command(app, global, action);
  add_allpairs_command(app, global, action);
  add_store_command(app, global, action);
  add_analyze_command(app, global, action);
  add_correspond_command(app, global, action);
  add_evaluate_command(app, global, action);
  add_ingest_command(app, global, action);
  add_render_command(app, global, action);
  add_report_command(app, global, action);
  add_blend_commands(app, global, action);
  add_blends_command(app, global, action);
  add_serve_command(app, global, action);
  add_query_command(app, global, action);
  // Benchmarks print figures (percentiles, rates, peak memory); each adds itself under `bench`.
  CLI::App* bench = app.add_subcommand("bench", "Measure speed and memory on a collection; prints figures");
  bench->require_subcommand(1);
  add_bench_correspond_command(*bench, global, action);
  add_bench_allpairs_command(*bench, global, action);
  add_bench_analyze_command(*bench, global, action);
  add_bench_ingest_command(*bench, global, action);
  add_bench_render_command(*bench, global, action);
  add_bench_blend_command(*bench, global, action);
  add_bench_blends_command(*bench, global, action);
  add_bench_serve_command(*bench, global, action);
  (void)bench;
  // The top-level examples go on last: CLI11 copies a parent's footer into subcommands created
  // after it, which put `topomorph info ...` under `store --help` and `bench --help`.
  app.footer(
      examples({"topomorph info ../shared/data/topoblend-CB1_CB2/Source/SimpleChair1.xml", "topomorph SUBCOMMAND --help"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  // TOPOMORPH_PARSE_ONLY=1: stop after the command line parsed (and passed every check). The
  // help-examples test runs every example this way; the example's own run is the slow test.
  if (const char* parse_only = std::getenv("TOPOMORPH_PARSE_ONLY"); parse_only != nullptr && std::string(parse_only) == "1")
    return kExitOk;
  configure_logging(global.log_level);
  try {
    return action ? action() : kExitUsage;
  } catch (...) {
    const char* kind = "error";
    const int code = exit_code_for_current_exception(&kind);
    try {
      throw;
    } catch (const std::exception& e) {
      spdlog::error("{}: {}", kind, e.what());
    } catch (...) {
      spdlog::error("{}: unknown exception", kind);
    }
    return code;
  }
}
