// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what every CLI subcommand shares.
#include "engine/cli/command.h"

#include <fmt/format.h>

#include <cmath>

namespace topomorph::engine {

std::string examples(std::initializer_list<const char*> lines) {
  std::string out = "\nExamples:\n";
  for (const char* line : lines) out += std::string("  ") + line + "\n";
  return out;
}

CLI::Validator finite_in(double lo, double hi) {
  const std::string range =
      std::isinf(hi) ? fmt::format("a finite number ≥ {}", lo) : fmt::format("a finite number in [{}, {}]", lo, hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || value < lo || value > hi)
          return "'" + text + "' is not " + range;
        return {};
      },
      std::isinf(hi) ? fmt::format("FLOAT ≥ {}", lo) : fmt::format("FLOAT in [{} - {}]", lo, hi));
}

CLI::Validator count_in(std::uint64_t lo, std::uint64_t hi) {
  const std::string range = hi == UINT64_MAX ? fmt::format("an integer ≥ {}", lo) : fmt::format("an integer in [{}, {}]", lo, hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::uint64_t value = 0;
        if (text.empty() || text[0] == '-' || !CLI::detail::lexical_cast(text, value) || value < lo || value > hi)
          return "'" + text + "' is not " + range;
        return {};
      },
      hi == UINT64_MAX ? fmt::format("INT ≥ {}", lo) : fmt::format("INT in [{} - {}]", lo, hi));
}

CLI::Validator thread_count() { return count_in(0, 4096); }

}  // namespace topomorph::engine
