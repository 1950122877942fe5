// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: strict number parsing for the text formats.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace topomorph::storage::detail {

/// Whitespace-separated tokens of `text`.
[[nodiscard]] std::vector<std::string_view> split_whitespace(std::string_view text);

/// The token as a double, or nullopt when it is not entirely a number. "nan"/"inf" parse (so the
/// caller can report them as non-finite rather than as garbage).
[[nodiscard]] std::optional<double> parse_double(std::string_view token);

/// The token as a non-negative integer, or nullopt.
[[nodiscard]] std::optional<long long> parse_integer(std::string_view token);

}  // namespace topomorph::storage::detail
