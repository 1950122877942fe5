// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the run mechanism every run kind shares: storage/batch_log.h (journaled immutable
// batches, lost-batch recovery, task-order iteration), storage/run_journal.h, and the record bytes
// of storage/pair_record.h.
#include "storage/batch_log.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/pair_record.h"
#include "storage/result_schema.h"
#include "storage/run_journal.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::storage;
using topomorph::testing::TempDir;
namespace fs = std::filesystem;

const BatchHeader kRun{"test-kind", "0123456789abcdef", 0};

TaskRecord record(std::uint64_t task) {
  return {task, "record of task " + std::to_string(task), 0.25 * static_cast<double>(task)};
}

std::vector<std::uint64_t> visited(const BatchLog& log, std::size_t window) {
  std::vector<std::uint64_t> tasks;
  log.for_each_in_task_order(window, [&](std::uint64_t t, std::string_view bytes, double seconds) {
    EXPECT_EQ(bytes, record(t).bytes);
    EXPECT_EQ(seconds, record(t).seconds);
    tasks.push_back(t);
  });
  return tasks;
}

void flip_bytes(const fs::path& path, std::uintmax_t offset, std::size_t count) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  std::string bytes(count, '\0');
  f.read(bytes.data(), static_cast<std::streamsize>(count));
  for (char& c : bytes) c = static_cast<char>(~c);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(bytes.data(), static_cast<std::streamsize>(count));
}

TEST(BatchLog, CommitsJournalsAndReadsBackInTaskOrderAtAnyWindow) {
  const TempDir tmp;
  {
    auto log = BatchLog::open(tmp / "run", kRun, 10);
    log.commit({record(5), record(1)});
    log.commit({record(3)});
    log.commit({record(9), record(0), record(7)});
    EXPECT_EQ(log.committed_count(), 6u);
    EXPECT_TRUE(log.is_committed(7));
    EXPECT_FALSE(log.is_committed(2));
    EXPECT_THROW(log.commit({record(3)}), InvalidInput);   // never twice
    EXPECT_THROW(log.commit({record(10)}), InvalidInput);  // out of range
    EXPECT_THROW(log.commit({record(2), record(2)}), InvalidInput);
  }
  const auto log = BatchLog::open(tmp / "run", kRun, 10);
  EXPECT_EQ(log.committed_count(), 6u);
  EXPECT_EQ(log.batch_count(), 3u);
  const std::vector<std::uint64_t> order{0, 1, 3, 5, 7, 9};
  for (std::size_t window : {0u, 1u, 2u, 5u}) EXPECT_EQ(visited(log, window), order) << window;
  const Journal journal = read_journal(tmp / "run" / schema::kJournalFile);
  ASSERT_EQ(journal.entries.size(), 3u);
  EXPECT_EQ(journal.entries[2].count, 3u);
  EXPECT_EQ(journal.entries[2].hash, file_hash(batch_path(tmp / "run", journal.entries[2].file)));
  // A reader following the journal reads only what is new.
  const Journal tail = read_journal(tmp / "run" / schema::kJournalFile, journal.entries.size() > 0 ? journal.whole_bytes : 0);
  EXPECT_TRUE(tail.entries.empty());
}

TEST(BatchReader, ReadsEachRecordOfABatchAsWrittenAndTheWholeFileAgrees) {
  const TempDir tmp;
  std::vector<TaskRecord> records;
  for (std::uint64_t t : {8u, 2u, 5u, 11u}) records.push_back(record(t));
  records.push_back({20, std::string(100000, 'x') + "end", 1.5});  // larger than any old 4 KiB chunk
  records.push_back({21, "", 0.0});                                // an empty record
  const fs::path path = tmp / "batch.h5";
  write_batch_file(path, {"test-kind", "0123456789abcdef", 3}, records);
  const BatchReader reader = BatchReader::open(path);
  EXPECT_EQ(reader.header().seq, 3u);
  EXPECT_EQ(reader.tasks(), (std::vector<std::uint64_t>{2, 5, 8, 11, 20, 21}));
  const BatchContents whole = read_batch_file(path);
  for (std::size_t i = 0; i < reader.size(); ++i) {
    EXPECT_EQ(reader.record(i), whole.record(i)) << i;
    EXPECT_EQ(reader.seconds(i), whole.seconds[i]) << i;
  }
  EXPECT_EQ(reader.record(4).size(), 100003u);
  EXPECT_EQ(reader.record(0), record(2).bytes);
  EXPECT_THROW((void)reader.record(6), std::out_of_range);
}

TEST(BatchLog, ATornLastLineIsCutAndABatchOfAnotherRunCountsAsLost) {
  const TempDir tmp;
  const fs::path dir = tmp / "run";
  {
    auto log = BatchLog::open(dir, kRun, 8);
    log.commit({record(0), record(1)});
  }
  { std::ofstream(dir / schema::kJournalFile, std::ios::app) << "commit 1 batch-00000001.h5 3 0123"; }
  {
    auto log = BatchLog::open(dir, kRun, 8);
    EXPECT_EQ(log.committed_count(), 2u);
    EXPECT_TRUE(log.lost().empty());
    log.commit({record(4)});
  }
  EXPECT_EQ(read_journal(dir / schema::kJournalFile).entries.size(), 2u);
  // The same folder opened as another run: its batches are not this run's.
  const auto other = BatchLog::open(dir, {"test-kind", "ffffffffffffffff", 0}, 8);
  EXPECT_EQ(other.committed_count(), 0u);
  ASSERT_EQ(other.lost().size(), 2u);
  EXPECT_NE(other.lost()[0].reason.find("another run"), std::string::npos) << other.lost()[0].reason;
}

TEST(BatchLog, DamagedOrMissingBatchesAreSetAsideAndTheirTasksRecomputed) {
  const TempDir tmp;
  const fs::path dir = tmp / "run";
  {
    auto log = BatchLog::open(dir, kRun, 9);
    log.commit({record(0), record(1), record(2)});
    log.commit({record(3), record(4), record(5)});
    log.commit({record(6), record(7), record(8)});
  }
  flip_bytes(batch_path(dir, batch_name(1)), 600, 8);
  fs::remove(batch_path(dir, batch_name(2)));
  {
    auto log = BatchLog::open(dir, kRun, 9);
    ASSERT_EQ(log.lost().size(), 2u);
    EXPECT_EQ(log.lost()[0].file, batch_name(1));
    EXPECT_NE(log.lost()[0].reason.find("hash"), std::string::npos) << log.lost()[0].reason;
    EXPECT_EQ(log.lost()[1].records, 3u);
    EXPECT_NE(log.lost()[1].reason.find("missing"), std::string::npos);
    EXPECT_EQ(log.committed_count(), 3u);
    for (std::uint64_t t = 3; t < 9; ++t) EXPECT_FALSE(log.is_committed(t));
    EXPECT_TRUE(fs::exists(dir / schema::kBatchDir / (".lost-" + batch_name(1))));
    // The journal names only the batches that count, so every reader agrees.
    EXPECT_EQ(read_journal(dir / schema::kJournalFile).entries.size(), 1u);
    std::vector<TaskRecord> again;
    for (std::uint64_t t = 3; t < 9; ++t) again.push_back(record(t));
    log.commit(std::move(again));  // a new batch number, never a lost one's name
  }
  const auto log = BatchLog::open(dir, kRun, 9);
  EXPECT_TRUE(log.lost().empty());
  EXPECT_EQ(log.committed_count(), 9u);
  EXPECT_EQ(visited(log, 4), (std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(BatchLog, PublishedFilesAreJournaledWithTheirHash) {
  const TempDir tmp;
  const fs::path dir = tmp / "run";
  const auto log = BatchLog::open(dir, kRun, 1);
  write_file_atomically(dir / ".out.tmp", "consolidated bytes");
  log.publish(dir / ".out.tmp", "out.bin");
  EXPECT_FALSE(fs::exists(dir / ".out.tmp"));
  const Journal journal = read_journal(dir / schema::kJournalFile);
  const JournalEntry* sealed = last_publish(journal, "out.bin");
  ASSERT_NE(sealed, nullptr);
  EXPECT_EQ(sealed->count, 18u);
  EXPECT_EQ(sealed->hash, content_hash("consolidated bytes"));
  EXPECT_EQ(sealed->hash, file_hash(dir / "out.bin"));
  EXPECT_EQ(last_publish(journal, "other"), nullptr);
}

TEST(RunJournal, MalformedWholeLinesAreNamedWithTheirLine) {
  const TempDir tmp;
  testing::write_text(tmp / "journal.log", "commit 0 batch-00000000.h5 2 0123456789abcdef\ncommit zero x\n");
  try {
    (void)read_journal(tmp / "journal.log");
    FAIL() << "accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("journal.log:2"), std::string::npos) << e.what();
  }
  testing::write_text(tmp / "j2.log", "commit 0 ../escape.h5 2 0123456789abcdef\n");
  EXPECT_THROW((void)read_journal(tmp / "j2.log"), StoreError);
}

TEST(PairRecordCodec, RoundTripsEveryFieldAndRefusesDamagedBytes) {
  PairRecord r;
  r.source = 3;
  r.target = 70000;
  r.ok = true;
  r.reversed = true;
  r.target_turns = 2;
  r.energy = 0.125;
  r.energy_forward = 0.5;
  r.energy_backward = 0.125;
  r.deformation = 0.1;
  r.connectivity = 0.2;
  r.split = 0.0;
  r.part_pairs = {{0, 1, 2, 1, 0, 2, 1}, {0, 1, 3, 1, 0, 2, 0}, {1, 5, schema::kNoPart, 4, 1, 0, schema::kNoPiece}};
  r.unmatched = {{1, 7}, {0, 2}};
  const std::string bytes = encode_pair_record(r);
  EXPECT_EQ(decode_pair_record(bytes), r);
  const PairRecord failed = failed_pair_record(1, 2, "pair (1, 2) failed: because");
  EXPECT_EQ(decode_pair_record(encode_pair_record(failed)), failed);
  for (std::size_t cut = 0; cut < bytes.size(); cut += 7)
    EXPECT_THROW((void)decode_pair_record(bytes.substr(0, cut)), FormatError);
  EXPECT_THROW((void)decode_pair_record(bytes + "x"), FormatError);
  std::string other = bytes;
  other[0] = 9;  // another record format
  EXPECT_THROW((void)decode_pair_record(other), FormatError);
}

}  // namespace
}  // namespace topomorph
