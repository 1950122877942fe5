// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the subcommands of the gRPC query service (engine/service/), registered like those of
// engine/cli/command.h.
#pragma once

#include "engine/cli/command.h"

namespace topomorph::engine {

/// `topomorph serve RESULTS`: the query service over a store.
void add_serve_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
/// `topomorph query ADDRESS ...`: a client of it.
void add_query_command(CLI::App& app, const GlobalOptions& global, CommandAction& action);
/// `topomorph bench serve RESULTS`: its latency and throughput.
void add_bench_serve_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action);

}  // namespace topomorph::engine
