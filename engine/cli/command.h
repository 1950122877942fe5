// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what every CLI subcommand shares.
#pragma once

#include <CLI/CLI.hpp>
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
void add_bench_allpairs_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);
void add_correspond_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_evaluate_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_bench_correspond_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);
void add_ingest_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
void add_bench_ingest_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);

/// The footer of a subcommand's --help: its examples, one per line.
[[nodiscard]] std::string examples(std::initializer_list<const char*> lines);

}  // namespace topomorph::engine
