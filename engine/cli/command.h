// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what every CLI subcommand shares.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <string>

namespace topomorph::engine {

/// Flags that apply to every subcommand.
struct GlobalOptions {
  bool json = false;  ///< machine-readable data on stdout
  std::string log_level = "info";
  /// Read meshes that shape files reference outside their own folder tree (off: such a reference
  /// makes the shape invalid; storage::ReadShapeOptions::allow_outside_meshes).
  bool allow_outside_meshes = false;
};

/// The action a parsed subcommand runs; returns the process exit code.
using CommandAction = std::function<int()>;

/// Each subcommand registers itself on the app and, when chosen, stores its action in `action`.
void add_info_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_validate_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_convert_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_generate_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_allpairs_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_store_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_analyze_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_bench_allpairs_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);
void add_correspond_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_evaluate_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_bench_correspond_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);
void add_bench_analyze_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);
void add_ingest_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_bench_ingest_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);
void add_render_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_bench_render_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);
/// `blend`, `blend-at` and `blend-show` (engine/cli/blend_command.cpp); `bench blend`.
void add_blend_commands(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_bench_blend_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);
/// `blends RESULTS` (engine/cli/blends_command.cpp): blends at scale over an all-pairs store; `bench blends`.
void add_blends_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_bench_blends_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);
void add_transfer_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_mesh_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
/// `report RESULTS --out DIR`: the offline HTML report of a store (engine/cli/report_command.cpp).
void add_report_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);

/// The footer of a subcommand's --help: its examples, one per line. Every line is executed by
/// tests/engine/cli_examples_test.cpp (it walks `--help` of every subcommand), so an example must
/// run as written in that test's sandbox (see the fixtures it prepares).
[[nodiscard]] std::string examples(std::initializer_list<const char*> lines);

/// The seed every seeded subcommand defaults to (`--seed`).
inline constexpr std::uint64_t kDefaultSeed = 2026;

/// Parse-time check of a floating-point option: the value must be a finite number within
/// [lo, hi] (CLI::Range lets NaN through). A bad value exits 64 naming the flag, before any work.
[[nodiscard]] CLI::Validator finite_in(double lo, double hi);

/// Parse-time check of a count option: an integer ≥ `lo` (and ≤ `hi`), with a short message
/// (CLI::PositiveNumber prints a 309-digit range).
[[nodiscard]] CLI::Validator count_in(std::uint64_t lo, std::uint64_t hi = UINT64_MAX);

/// `--threads N`: 0 (every core this process may use) up to 4096; more threads than cores are
/// capped by oneTBB, and commands report the number actually used.
[[nodiscard]] CLI::Validator thread_count();

}  // namespace topomorph::engine
