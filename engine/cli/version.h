// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the version text, with the versions of every library this build links.
#pragma once

#include <string>

namespace topomorph::engine {

[[nodiscard]] std::string version_text();

}  // namespace topomorph::engine
