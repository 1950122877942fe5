// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the GeoTopo matcher flags, defined once and shared by every subcommand that runs it.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/geotopo/geotopo_options.h"

namespace topomorph::engine {

/// Which of the shared flags a subcommand takes.
struct GeoTopoFlagSet {
  /// `--full-energy` (the full-recompute oracle instead of the incremental energy). Off for
  /// `bench correspond`, whose own `--full-energy` times both and prints the ratio.
  bool full_energy = true;
};

/// Adds the option group "GeoTopo" to `cmd`: --beam-local, --beam-global, --no-gates, --samples,
/// --thesis-energy, --hull-solidity, --no-symmetry, --one-direction, --no-turn, --no-turn-test,
/// --cover-distance, --no-expand, --coarse and (per `set`) --full-energy. Parsing writes into
/// `options`, which must outlive the parse; fields without a flag keep their value. Values out of
/// range (k < 1, K < 1, e < 2, X < 0 or not finite) fail the parse with a CLI::ValidationError
/// naming the flag (exit 64).
void add_geotopo_flags(CLI::App* cmd, GeoTopoOptions& options, GeoTopoFlagSet set = {});

/// The flags that reproduce `options` when parsed by add_geotopo_flags over default options (only
/// the fields that differ from the defaults and have a flag), e.g. {"--cover-distance", "0.02"};
/// for handing a run's options to a child process. Fields without a flag are not rendered.
[[nodiscard]] std::vector<std::string> geotopo_flag_arguments(const GeoTopoOptions& options);

}  // namespace topomorph::engine
