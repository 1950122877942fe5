// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: whole-file reads and atomic writes, with errors that name the file.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace topomorph::storage {

/// The whole file as bytes. \throw MissingInput when it does not exist or cannot be opened.
[[nodiscard]] std::string read_file(const std::filesystem::path& path);

/// Writes `bytes` to `path` atomically (temporary file in the same folder, fsync, rename).
/// \throw CannotCreate when the folder or file cannot be created; IoError when a write fails.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

/// Shortest decimal text that reads back as exactly the same double.
[[nodiscard]] std::string exact_number(double value);

}  // namespace topomorph::storage
