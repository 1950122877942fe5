// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what every CLI subcommand shares.
#include "engine/cli/command.h"

namespace topomorph::engine {

std::string examples(std::initializer_list<const char*> lines) {
  std::string out = "\nExamples:\n";
  for (const char* line : lines) out += std::string("  ") + line + "\n";
  return out;
}

}  // namespace topomorph::engine
