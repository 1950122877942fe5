// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the writer of an all-pairs run (README "Result store"; layout in result_schema.h).
//
// A store is a folder RESULTS/ whose top level is the all-pairs run folder (batch_log.h):
//   manifest.json      run identity (collection, method, seed, matcher parameters, shape graphs)
//   batches/*.h5       immutable batch files of encoded PairRecords, task id = canonical pair index
//   journal.log        commit lines of batches, publish lines of consolidated files (with hashes)
//   results.h5         the consolidated result set, rebuilt from the batches in canonical pair order,
//                      so its bytes depend only on the collection, the parameters and the code
//   timing.h5          wall-clock figures (never part of a comparison)
// Other run kinds (blends, analyses) live in sub-folders of RESULTS/ and use the same mechanism.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/common/pair_index.h"
#include "storage/allpairs_manifest.h"
#include "storage/batch_log.h"
#include "storage/pair_record.h"

namespace topomorph::storage {

/// Wall-clock facts of a run, written to timing.h5.
struct RunTiming {
  double wall_seconds = 0.0;
  std::uint32_t ranks = 1;
  std::uint32_t threads_per_rank = 1;
};

/// The single writer of a store's all-pairs run (MPI rank 0 or the only process).
/// Thread-safety: one thread at a time.
class AllPairsStore {
 public:
  /// Opens `dir` for a run of `manifest`. A new or empty folder becomes a new store. An existing
  /// store is continued only with `resume` and only when its manifest has the same fingerprint,
  /// method, seed and parameters; anything else is refused and the store is left untouched. A
  /// parameter mismatch names the first differing key (in key order) with both values. On resume,
  /// batches that are missing or damaged are set aside and their pairs computed again (lost()).
  /// \throw StoreError naming the folder and the mismatch; CannotCreate when the folder cannot be made
  [[nodiscard]] static AllPairsStore open(const std::filesystem::path& dir, AllPairsManifest manifest, bool resume);

  [[nodiscard]] const AllPairsManifest& manifest() const { return manifest_; }
  [[nodiscard]] const std::filesystem::path& dir() const { return log_->dir(); }
  [[nodiscard]] std::uint64_t pair_total() const { return log_->task_total(); }
  [[nodiscard]] bool is_committed(std::uint64_t pair) const { return log_->is_committed(pair); }
  [[nodiscard]] std::uint64_t committed_count() const { return log_->committed_count(); }
  [[nodiscard]] std::size_t batch_count() const { return log_->batch_count(); }
  /// Batches a resume found missing or damaged (their pairs are not committed any more).
  [[nodiscard]] const std::vector<LostBatch>& lost() const { return log_->lost(); }

  /// Writes `records` (task = canonical pair index, bytes = encode_pair_record) as one immutable
  /// batch and journals it; on return it survives kill -9. \pre tasks valid and not yet committed
  /// \throw IoError / CannotCreate: nothing of the batch counts; earlier batches are untouched
  void commit(std::vector<TaskRecord> records);
  /// The same for records not yet encoded (tests, tools). Each record's pair must match its task.
  void commit_records(const std::vector<PairRecord>& records);

  /// Writes results.h5 (and timing.h5) from every committed batch, each under a temporary name then
  /// published with its hash in the journal. Records are read one at a time with at most
  /// `window_pairs` batch files open (0 = 64); the bytes written do not depend on it. \throw IoError, StoreError
  void consolidate(const RunTiming& timing, std::size_t window_pairs = 0) const;

 private:
  AllPairsStore() = default;
  AllPairsManifest manifest_;
  std::optional<BatchLog> log_;
};

}  // namespace topomorph::storage
