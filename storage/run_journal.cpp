// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the journal of a run folder.
#include "storage/run_journal.h"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>

#include "core/common/errors.h"
#include "storage/file_util.h"
#include "storage/result_schema.h"

namespace topomorph::storage {

Journal parse_journal(std::string_view text, std::string_view name, std::uintmax_t from) {
  Journal journal;
  journal.file_bytes = text.size();
  if (from > text.size()) throw StoreError(std::string(name) + ": journal is shorter than before (replaced or cut)");
  std::size_t pos = static_cast<std::size_t>(from);
  auto line_no = static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
  while (true) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) break;
    ++line_no;
    std::istringstream line{std::string(text.substr(pos, nl - pos))};
    std::string word, extra;
    JournalEntry e;
    bool ok = false;
    if (line >> word) {
      if (word == schema::kJournalCommit) {
        e.kind = JournalEntry::Kind::Commit;
        ok = static_cast<bool>(line >> e.seq >> e.file >> e.count >> e.hash);
      } else if (word == schema::kJournalPublish) {
        e.kind = JournalEntry::Kind::Publish;
        ok = static_cast<bool>(line >> e.file >> e.count >> e.hash);
      }
    }
    // A file name is one plain name inside the run folder: no separator, not "." or "..".
    if (!ok || (line >> extra) || e.file.find('/') != std::string::npos || e.file == "." || e.file == ".." || e.hash.size() != 16)
      throw StoreError(fmt::format("{}:{}: malformed journal line", name, line_no));
    journal.entries.push_back(std::move(e));
    pos = nl + 1;
  }
  journal.whole_bytes = pos;
  return journal;
}

Journal read_journal(const std::filesystem::path& path, std::uintmax_t from) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Journal{};
  return parse_journal(read_file(path), path.string(), from);
}

std::string commit_line(std::uint64_t seq, const std::string& file, std::uint64_t records, const std::string& hash) {
  return fmt::format("{} {} {} {} {}\n", schema::kJournalCommit, seq, file, records, hash);
}

std::string publish_line(const std::string& file, std::uint64_t bytes, const std::string& hash) {
  return fmt::format("{} {} {} {}\n", schema::kJournalPublish, file, bytes, hash);
}

const JournalEntry* last_publish(const Journal& journal, const std::string& file) {
  for (auto it = journal.entries.rbegin(); it != journal.entries.rend(); ++it)
    if (it->kind == JournalEntry::Kind::Publish && it->file == file) return &*it;
  return nullptr;
}

}  // namespace topomorph::storage
