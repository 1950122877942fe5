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

/// Adds the option group "GeoTopo" to `cmd`: `--preset default|thesis` and one flag per field of
/// the option table (core/geotopo/geotopo_option_table.h; `--full-energy` per `set`). Once `cmd`
/// is parsed, `options` (which must outlive the parse) becomes the preset with every given flag
/// applied on top, wherever it stood; fields without a flag take the preset's value. Values out of
/// range (k < 1, e < 2, a negative distance, not finite) or unknown names fail the parse with a
/// CLI::ValidationError naming the flag (exit 64). Uses `cmd`'s parse-complete callback.
void add_geotopo_flags(CLI::App* cmd, GeoTopoOptions& options, GeoTopoFlagSet set = {});

/// The flags that reproduce `options` when parsed by add_geotopo_flags without a preset (only the
/// fields that differ from the defaults and have a flag), e.g. {"--cover-distance", "0.02"}; for
/// handing a run's options to a child process. Fields without a flag are not rendered.
[[nodiscard]] std::vector<std::string> geotopo_flag_arguments(const GeoTopoOptions& options);

}  // namespace topomorph::engine
