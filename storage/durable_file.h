// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the one mechanism for crash-safe files. A file gets its final name only once it is
// complete and on disk (temporary name, fsync, rename, fsync of the folder), so a reader never sees
// a half-written file and `kill -9` at any moment leaves either the old file or the new one.
// Journals grow by whole fsynced appends; a torn last line is cut by their reader.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace topomorph::storage {

/// The name a file is written under before publish_file(): ".NAME.tmp" in the same folder.
[[nodiscard]] std::filesystem::path temporary_path(const std::filesystem::path& final_path);

/// Writes `bytes` to `path` atomically (temporary_path, fsync, rename, fsync of the folder).
/// \throw CannotCreate when the folder or file cannot be created; IoError when a write fails
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

/// Gives a complete, closed file written at `tmp` its final name: fsync, rename, fsync of the
/// folder. On failure `tmp` is removed and `final_path` is untouched. \throw IoError
void publish_file(const std::filesystem::path& tmp, const std::filesystem::path& final_path);

/// Appends `text` to `path` (created when absent) and fsyncs it before returning.
/// \throw IoError naming the file (disk full, permissions)
void append_durably(const std::filesystem::path& path, std::string_view text);

/// Cuts `path` to its first `size` bytes and fsyncs it. \throw IoError
void truncate_durably(const std::filesystem::path& path, std::uintmax_t size);

/// fsync of a folder, so a rename inside it survives a crash (best effort where refused).
void sync_dir(const std::filesystem::path& dir);

/// XXH3 (64-bit) of a byte string, 16 lower-case hex digits: the store's checksum of files.
[[nodiscard]] std::string content_hash(std::string_view bytes);
/// content_hash of a file's bytes, streamed (constant memory). \throw MissingInput, IoError
[[nodiscard]] std::string file_hash(const std::filesystem::path& path);

}  // namespace topomorph::storage
