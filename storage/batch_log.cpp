// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the journaled batches of one run folder.
#include "storage/batch_log.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/result_schema.h"

namespace topomorph::storage {
namespace fs = std::filesystem;

namespace {

/// Default number of batch files open at once while visiting records in task order.
constexpr std::size_t kMaxOpenBatches = 64;

fs::path journal_path(const fs::path& dir) { return dir / schema::kJournalFile; }

/// Why a journaled batch cannot be used, or empty when it can (tasks then hold its ids).
std::string verify_batch(const fs::path& dir, const JournalEntry& e, const BatchHeader& identity,
                         std::vector<std::uint64_t>& tasks) {
  const fs::path path = batch_path(dir, e.file);
  std::error_code ec;
  if (!fs::exists(path, ec)) return "journaled but missing";
  try {
    // The hash first: HDF5 is not hardened against damaged files, so nothing parses a batch whose
    // bytes are not the ones journaled.
    if (file_hash(path) != e.hash) return "content differs from the journal's hash (modified or damaged)";
    const BatchContents b = read_batch_file(path);
    if (b.header.run_kind != identity.run_kind || b.header.fingerprint != identity.fingerprint)
      return fmt::format("belongs to another run ({} {}, expected {} {})", b.header.run_kind, b.header.fingerprint,
                         identity.run_kind, identity.fingerprint);
    if (b.size() != e.count) return fmt::format("holds {} records but the journal says {}", b.size(), e.count);
    tasks = b.tasks;
  } catch (const Error& err) {
    return err.what();
  }
  return {};
}

}  // namespace

fs::path batch_path(const fs::path& dir, const std::string& name) { return dir / schema::kBatchDir / name; }

std::string batch_name(std::uint64_t seq) { return fmt::format("{}{:08d}.h5", schema::kBatchPrefix, seq); }

BatchLog BatchLog::open(const fs::path& dir, const BatchHeader& identity, std::uint64_t task_total) {
  BatchLog log;
  log.dir_ = dir;
  log.identity_ = identity;
  log.committed_.assign(task_total, false);
  std::error_code ec;
  fs::create_directories(dir / schema::kBatchDir, ec);
  if (ec) throw CannotCreate((dir / schema::kBatchDir).string() + ": cannot create (" + ec.message() + ")");

  const fs::path jpath = journal_path(dir);
  Journal journal = read_journal(jpath);
  if (journal.file_bytes != journal.whole_bytes) truncate_durably(jpath, journal.whole_bytes);  // torn last line

  std::vector<JournalEntry> kept;
  for (const JournalEntry& e : journal.entries) {
    if (e.kind != JournalEntry::Kind::Commit) {
      kept.push_back(e);
      continue;
    }
    std::vector<std::uint64_t> tasks;
    if (const std::string why = verify_batch(dir, e, identity, tasks); !why.empty()) {
      log.lost_.push_back({e.file, e.count, why});
      log.next_seq_ = std::max(log.next_seq_, e.seq + 1);
      continue;
    }
    for (std::uint64_t t : tasks) {
      if (t >= task_total) throw StoreError(fmt::format("{}: task {} out of range (run has {})", e.file, t, task_total));
      if (log.committed_[t]) throw StoreError(fmt::format("{}: task {} committed twice", e.file, t));
      log.committed_[t] = true;
      ++log.committed_count_;
    }
    log.batches_.push_back(e.file);
    log.next_seq_ = std::max(log.next_seq_, e.seq + 1);
    kept.push_back(e);
  }
  if (!log.lost_.empty()) {
    // Set the lost batches aside (never deleted: they may help a post-mortem) and journal only the
    // batches that count, so every later reader agrees with this writer.
    for (const LostBatch& lost : log.lost_) {
      const fs::path from = batch_path(dir, lost.file);
      if (fs::exists(from, ec)) fs::rename(from, dir / schema::kBatchDir / (".lost-" + lost.file), ec);
    }
    std::string text;
    for (const JournalEntry& e : kept)
      text += e.kind == JournalEntry::Kind::Commit ? commit_line(e.seq, e.file, e.count, e.hash)
                                                   : publish_line(e.file, e.count, e.hash);
    write_file_atomically(jpath, text);
  }
  return log;
}

void BatchLog::commit(std::vector<TaskRecord> records) {
  if (records.empty()) return;
  std::sort(records.begin(), records.end(), [](const TaskRecord& a, const TaskRecord& b) { return a.task < b.task; });
  for (std::size_t k = 0; k < records.size(); ++k) {
    const std::uint64_t t = records[k].task;
    TOPOMORPH_CHECK(t < task_total(), fmt::format("task {} out of range (run has {})", t, task_total()));
    TOPOMORPH_CHECK(!committed_[t], fmt::format("task {} already committed", t));
    TOPOMORPH_CHECK(k == 0 || records[k - 1].task != t, fmt::format("task {} twice in one batch", t));
  }
  const std::string name = batch_name(next_seq_);
  const fs::path path = batch_path(dir_, name);
  const std::size_t count = records.size();
  std::vector<std::uint64_t> tasks;
  tasks.reserve(count);
  for (const TaskRecord& r : records) tasks.push_back(r.task);
  write_batch_file(path, {identity_.run_kind, identity_.fingerprint, next_seq_}, std::move(records));
  append_durably(journal_path(dir_), commit_line(next_seq_, name, count, file_hash(path)));
  for (std::uint64_t t : tasks) committed_[t] = true;
  committed_count_ += count;
  batches_.push_back(name);
  ++next_seq_;
}

void BatchLog::for_each_in_task_order(std::size_t max_open,
                                      const std::function<void(std::uint64_t, std::string_view, double)>& visit) const {
  struct Ref {
    std::uint64_t task;
    std::uint32_t batch;
    std::uint32_t row;
  };
  std::vector<Ref> refs;
  refs.reserve(committed_count_);
  std::vector<std::uint32_t> remaining(batches_.size(), 0);  // rows of each batch not visited yet
  for (std::size_t b = 0; b < batches_.size(); ++b) {
    const auto tasks = read_batch_tasks(batch_path(dir_, batches_[b]));
    for (std::size_t r = 0; r < tasks.size(); ++r)
      refs.push_back({tasks[r], static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(r)});
    remaining[b] = static_cast<std::uint32_t>(tasks.size());
  }
  std::sort(refs.begin(), refs.end(), [](const Ref& a, const Ref& b) { return a.task < b.task; });
  // Each record is read once, from a batch kept open until its last record has been visited (or
  // until `limit` batches are open: the least recently used is closed, and reopened when needed).
  // Batches of one run cover nearby tasks, so a handful are open at a time.
  const std::size_t limit = max_open == 0 ? kMaxOpenBatches : max_open;
  struct Open {
    BatchReader reader;
    std::uint64_t used;
  };
  std::map<std::uint32_t, Open> open;
  std::uint64_t clock = 0;
  for (const Ref& ref : refs) {
    auto it = open.find(ref.batch);
    if (it == open.end()) {
      if (open.size() >= limit)
        open.erase(std::min_element(open.begin(), open.end(),
                                    [](const auto& a, const auto& b) { return a.second.used < b.second.used; }));
      it = open.emplace(ref.batch, Open{BatchReader::open(batch_path(dir_, batches_[ref.batch])), 0}).first;
    }
    it->second.used = ++clock;
    const std::string bytes = it->second.reader.record(ref.row);
    try {
      visit(ref.task, bytes, it->second.reader.seconds(ref.row));
    } catch (const FormatError& e) {  // a record the run kind cannot decode: name where it is
      throw FormatError(fmt::format("{} (task {}): {}", batch_path(dir_, batches_[ref.batch]).string(), ref.task, e.what()));
    }
    if (--remaining[ref.batch] == 0) open.erase(it);
  }
}

void BatchLog::publish(const fs::path& tmp, const std::string& name) const {
  const fs::path final_path = dir_ / name;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(tmp, ec);
  if (ec) throw IoError(tmp.string() + ": cannot stat (" + ec.message() + ")");
  const std::string hash = file_hash(tmp);
  publish_file(tmp, final_path);
  append_durably(journal_path(dir_), publish_line(name, size, hash));
}

bool is_empty_dir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && fs::directory_iterator(dir, ec) == fs::directory_iterator();
}

}  // namespace topomorph::storage
