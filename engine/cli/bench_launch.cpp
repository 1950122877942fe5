// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: launching the scale benchmarks' runs.
#include "engine/cli/bench_launch.h"

#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "core/common/errors.h"

namespace topomorph::engine {
namespace {

/// CPU seconds (user + system) of the waited-for children so far.
double children_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace

std::string self_binary() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("topomorph") : p.string();
}

std::string shell_quote(const std::string& s) { return "'" + s + "'"; }

std::string mpirun_prefix(int ranks) {
  return ranks > 0 ? fmt::format("mpirun --allow-run-as-root --oversubscribe --bind-to none -np {} ", ranks) : std::string();
}

LaunchResult launch_json(const std::string& command, int tolerated_exit) {
  LaunchResult r;
  std::string text;
  const double cpu0 = children_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw Error("bench: cannot start `" + command + "`");
  char buf[4096];
  for (std::size_t n = 0; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) text.append(buf, n);
  const int status = ::pclose(pipe);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_seconds = children_cpu_seconds() - cpu0;
  r.exit_code = status == -1 ? -1 : WEXITSTATUS(status);
  if (status == -1 || (r.exit_code != 0 && r.exit_code != tolerated_exit))
    throw Error(fmt::format("bench: `{}` failed (exit {})", command, r.exit_code));
  r.summary = nlohmann::json::parse(text, nullptr, false);
  if (r.summary.is_discarded()) throw Error(fmt::format("bench: `{}` printed no JSON summary: {}", command, text));
  return r;
}

}  // namespace topomorph::engine
