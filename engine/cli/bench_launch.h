// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: how the scale benchmarks (`bench allpairs`, `bench blends`) launch a run — this very
// binary again, as a plain process or under mpirun, with its JSON summary read from stdout and the
// wall and CPU seconds of the whole launch measured around it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace topomorph::engine {

/// The running topomorph binary (/proc/self/exe; "topomorph" when it cannot be read).
[[nodiscard]] std::string self_binary();

/// `s` in single quotes for /bin/sh (\pre s holds no single quote: paths and flags of the benches).
[[nodiscard]] std::string shell_quote(const std::string& s);

/// The command prefix that starts `ranks` local MPI ranks ("" for ranks == 0: a plain process).
/// --bind-to none: the default binding pins each of ≤ 2 ranks to one core (ECOSYSTEM-NOTES 5).
[[nodiscard]] std::string mpirun_prefix(int ranks);

/// What one launch printed and cost.
struct LaunchResult {
  nlohmann::json summary;   ///< the run's --json summary (its stdout)
  double wall_seconds = 0;  ///< from start to exit, as the bench saw it
  double cpu_seconds = 0;   ///< user + system of the launch and its children (every rank)
  int exit_code = 0;
};

/// Runs `command` with /bin/sh and parses its stdout as one JSON document. Exit 0 and
/// `tolerated_exit` (a run with some failed tasks, still measured) are accepted.
/// \throw Error naming the command when it cannot start, exits otherwise, or prints no JSON
[[nodiscard]] LaunchResult launch_json(const std::string& command, int tolerated_exit);

}  // namespace topomorph::engine
