// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: facts about the CGAL this build compiles against.
#pragma once

#include <string>

namespace topomorph {

/// CGAL's version string, e.g. "5.5.1".
[[nodiscard]] std::string cgal_version();

}  // namespace topomorph
