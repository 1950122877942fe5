// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the journaled batches of one run folder — the single crash-safe commit mechanism of
// every run kind (all-pairs, blends). A run folder holds
//   manifest.json   the run's identity (written once by the kind's store)
//   batches/        immutable batch files (batch_file.h), each published complete
//   journal.log     one fsynced line per committed batch and per published consolidated file
// A batch counts once its journal line is whole, so `kill -9` at any moment loses at most the
// batches in flight; the consolidated file is rebuilt from the batches in task order, so its
// bytes never depend on how or when the tasks were committed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "storage/batch_file.h"
#include "storage/run_journal.h"

namespace topomorph::storage {

/// A journaled batch that a writer could not use: missing, damaged (hash), unreadable or of
/// another run. Its tasks count as not committed, so a resume computes them again.
struct LostBatch {
  std::string file;
  std::uint64_t records = 0;
  std::string reason;
};

/// Writer of the batches of one run folder. Thread-safety: one thread at a time.
class BatchLog {
 public:
  /// Opens the batches of the run folder `dir` (created when absent) for run `identity` (kind and
  /// fingerprint; seq ignored) with task ids in [0, task_total). A torn last journal line is cut.
  /// Every journaled batch is verified against its journal hash and header; one that is missing or
  /// damaged is moved aside (batches/.lost-NAME), dropped from the journal (rewritten atomically)
  /// and reported in lost(), so its tasks are computed again.
  /// \throw StoreError when a task is committed twice or out of range; IoError
  [[nodiscard]] static BatchLog open(const std::filesystem::path& dir, const BatchHeader& identity, std::uint64_t task_total);

  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  [[nodiscard]] std::uint64_t task_total() const { return committed_.size(); }
  [[nodiscard]] bool is_committed(std::uint64_t task) const { return committed_[task]; }
  [[nodiscard]] std::uint64_t committed_count() const { return committed_count_; }
  [[nodiscard]] std::size_t batch_count() const { return batches_.size(); }
  [[nodiscard]] const std::vector<LostBatch>& lost() const { return lost_; }

  /// Writes `records` as one batch file and journals it; on return it survives kill -9.
  /// \pre every task < task_total(), distinct and not yet committed (checked)
  /// \throw IoError / CannotCreate (disk full, unwritable folder): nothing of the batch counts and
  ///        earlier batches and the journal are untouched
  void commit(std::vector<TaskRecord> records);

  /// Calls `visit` for every committed record in ascending task order. Each record is read once
  /// from its batch file, with at most `max_open` batch files open (0 = 64), so memory stays at the
  /// task index (16 bytes per task), the open batches' indexes and one record; what is visited
  /// does not depend on `max_open`. \throw StoreError, IoError
  void for_each_in_task_order(
      std::size_t max_open, const std::function<void(std::uint64_t task, std::string_view record, double seconds)>& visit) const;

  /// Gives the consolidated file written at `tmp` its final name `name` in the run folder and
  /// journals its size and hash (publish line), so readers can verify it before parsing it.
  void publish(const std::filesystem::path& tmp, const std::string& name) const;

 private:
  BatchLog() = default;
  std::filesystem::path dir_;
  BatchHeader identity_;
  std::vector<bool> committed_;
  std::uint64_t committed_count_ = 0;
  std::vector<std::string> batches_;  ///< journaled batch file names, in commit order
  std::uint64_t next_seq_ = 0;
  std::vector<LostBatch> lost_;
};

/// The path of batch file `name` of run folder `dir`.
[[nodiscard]] std::filesystem::path batch_path(const std::filesystem::path& dir, const std::string& name);
/// "batch-00000042.h5".
[[nodiscard]] std::string batch_name(std::uint64_t seq);
/// True when `dir` is an existing folder with nothing in it: a run folder every run kind may start
/// a new run in (anything else is continued only with --resume).
[[nodiscard]] bool is_empty_dir(const std::filesystem::path& dir);

}  // namespace topomorph::storage
