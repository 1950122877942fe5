// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: whole-file reads and exact numbers, with errors that name the file (atomic writes:
// storage/durable_file.h).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace topomorph::storage {

/// The whole file as bytes. \throw MissingInput when it does not exist or cannot be opened.
[[nodiscard]] std::string read_file(const std::filesystem::path& path);

/// Shortest decimal text that reads back as exactly the same double.
[[nodiscard]] std::string exact_number(double value);

}  // namespace topomorph::storage
