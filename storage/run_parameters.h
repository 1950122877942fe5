// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a run's parameters as canonical "key=value" lines (each ending in '\n', sorted by key),
// as every run kind records them in its manifest; a resume must bring the same lines.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace topomorph::storage {

/// The lines of a parameters text, without their '\n'.
[[nodiscard]] std::vector<std::string> parameter_lines(const std::string& text);
/// The text of parameter lines (each gets its '\n').
[[nodiscard]] std::string parameter_text(const std::vector<std::string>& lines);

/// Why the parameters `stored` (of the run in `where`) and `wanted` differ, naming the first
/// differing key (in key order) with both values; empty when equal.
[[nodiscard]] std::string parameter_mismatch(const std::string& where, const std::string& stored, const std::string& wanted);

}  // namespace topomorph::storage
