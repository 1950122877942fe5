// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the journal of a run folder — one fsynced line per committed batch or published
// consolidated file. A line counts only once it is whole; a torn last line (kill -9 during the
// append) is ignored by readers and cut by the next writer.
//
//   commit SEQ FILE ITEMS HASH     batch file FILE (under batches/) holds ITEMS records
//   publish FILE BYTES HASH        consolidated file FILE (in the run folder) as it was renamed
//
// HASH is storage::content_hash of the file's bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace topomorph::storage {

struct JournalEntry {
  enum class Kind { Commit, Publish };
  Kind kind = Kind::Commit;
  std::uint64_t seq = 0;    ///< Commit: batch sequence number
  std::string file;         ///< file name (no folder)
  std::uint64_t count = 0;  ///< Commit: records in the batch; Publish: file size in bytes
  std::string hash;
};

struct Journal {
  std::vector<JournalEntry> entries;  ///< whole lines, in file order
  std::uintmax_t whole_bytes = 0;     ///< length of the whole lines
  std::uintmax_t file_bytes = 0;      ///< length of the file (more when the last line is torn)
};

/// Parses journal text (the bytes of the file `name`) from byte `from` on, as read_journal.
/// \throw StoreError naming name:line for a malformed whole line
[[nodiscard]] Journal parse_journal(std::string_view text, std::string_view name, std::uintmax_t from = 0);

/// Reads a journal file (absent = empty) from byte `from` on (a reader following a growing journal
/// passes the previous whole_bytes; `from` must be the start of a line). whole_bytes and file_bytes
/// count from the start of the file. \throw StoreError naming file:line for a malformed whole line
[[nodiscard]] Journal read_journal(const std::filesystem::path& path, std::uintmax_t from = 0);

[[nodiscard]] std::string commit_line(std::uint64_t seq, const std::string& file, std::uint64_t records, const std::string& hash);
[[nodiscard]] std::string publish_line(const std::string& file, std::uint64_t bytes, const std::string& hash);

/// The last Publish entry of `file`, if any.
[[nodiscard]] const JournalEntry* last_publish(const Journal& journal, const std::string& file);

}  // namespace topomorph::storage
