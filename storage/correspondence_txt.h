// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the original correspondence.txt (ORIGINAL-CODE-FACTS §1.2), read as ground truth.
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "core/graph/correspondence.h"

namespace topomorph::storage {

/// Part-group blocks: a header line (`N`, or `hasScore N [nS nT]`), then N records of
/// `k name…` (source) and `m name…` (target), optionally a score; with three header counts, nS
/// and nT explicitly unmatched node indices follow (they add no match and are checked only for
/// being integers). \throw FormatError naming `name` and the record.
[[nodiscard]] std::vector<NamedPartMatch> parse_correspondence_txt(std::string_view text, std::string_view name);

/// Reads a correspondence.txt file. \throw MissingInput, FormatError.
[[nodiscard]] std::vector<NamedPartMatch> read_correspondence_txt(const std::filesystem::path& path);

}  // namespace topomorph::storage
