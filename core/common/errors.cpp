// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the one error vocabulary of every layer.
#include "core/common/errors.h"

namespace topomorph::detail {

void throw_check_failure(const char* file, int line, const std::string& message) {
  throw InvalidInput(message + " (check at " + file + ":" + std::to_string(line) + ")");
}

}  // namespace topomorph::detail
