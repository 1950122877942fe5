// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the HDF5 result store of an all-pairs run (schema in result_schema.h; README,
// "Result store").
//
// A store is a folder RESULTS/:
//   manifest.json      run identity (collection fingerprint, method, seed, matcher parameters, the
//                      shapes' graphs)
//   batches/*.h5       immutable batch files, each written under a temporary name, fsynced, renamed
//   journal.log        one fsynced line per committed batch; a batch counts once its line is whole
//   results.h5         the consolidated result set (a final merge of every committed batch, in
//                      canonical pair order, so its bytes depend only on the collection, the
//                      parameters and the code — not on ranks, threads, shard sizes or resumes)
//   timing.h5          wall-clock figures (never part of a comparison)
// `kill -9` at any moment loses at most the batches not yet in the journal; every file a reader
// opens was complete when it got its final name.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "storage/result_schema.h"

namespace topomorph::storage {

/// n(n-1)/2: the number of unordered pairs of n shapes.
[[nodiscard]] constexpr std::uint64_t pair_count(std::uint64_t n) { return n < 2 ? 0 : n * (n - 1) / 2; }
/// Canonical index of the unordered pair (i, j), i < j < n: (0,1), (0,2), ..., (0,n-1), (1,2), ...
[[nodiscard]] constexpr std::uint64_t pair_index(std::uint64_t i, std::uint64_t j, std::uint64_t n) {
  return i * n - i * (i + 1) / 2 + (j - i - 1);
}
/// Inverse of pair_index. \pre index < pair_count(n)
[[nodiscard]] std::pair<std::uint32_t, std::uint32_t> pair_at(std::uint64_t index, std::uint64_t n);

/// One shape as the store records it.
struct StoreShape {
  std::string name;         ///< file stem, unique in the collection
  std::string source_path;  ///< the file it was read from, as given on the command line
  std::string graph_json;   ///< native graph text (storage::format_native_graph), so the store is self-contained
  std::uint32_t part_count = 0;
  bool operator==(const StoreShape&) const = default;
};

/// A file left out of the run by --skip-bad, with the reason.
struct SkippedShape {
  std::string path;
  std::string reason;
  bool operator==(const SkippedShape&) const = default;
};

/// Everything that identifies a run: a store only ever holds results of one manifest.
struct RunManifest {
  std::string method;  ///< "geotopo" or "baseline"
  std::uint64_t seed = 0;
  /// Every matcher parameter as canonical `key=value` lines, each ending in '\n', sorted by key
  /// (workers::describe_parameters). Stored verbatim as the manifest's "parameters" array; empty =
  /// not recorded (stores written before topomorph recorded parameters lack the field).
  std::string parameters;
  std::vector<StoreShape> shapes;  ///< index = shape id
  std::vector<SkippedShape> skipped;
  std::string tool_version;  ///< topomorph version that created the store

  /// FNV-1a over every shape's name and graph text, 16 hex digits. Paths are not included, so a
  /// moved collection is still the same collection.
  [[nodiscard]] std::string fingerprint() const;
};

/// One computed unordered pair (source < target), in the store's own terms.
struct PairResult {
  std::uint32_t source = 0;
  std::uint32_t target = 0;
  bool ok = false;
  std::string error;  ///< why it failed (ok == false)
  bool reversed = false;
  double energy = std::numeric_limits<double>::quiet_NaN();
  double energy_forward = std::numeric_limits<double>::quiet_NaN();
  double energy_backward = std::numeric_limits<double>::quiet_NaN();
  double deformation = std::numeric_limits<double>::quiet_NaN();
  double connectivity = std::numeric_limits<double>::quiet_NaN();
  double split = std::numeric_limits<double>::quiet_NaN();
  std::vector<schema::PartPairRow> part_pairs;  ///< expanded matches, in match order
  std::vector<schema::UnmatchedRow> unmatched;
  double seconds = 0.0;  ///< wall time; goes to timing.h5 only
};

/// Wall-clock facts of a run, written to timing.h5.
struct RunTiming {
  double wall_seconds = 0.0;
  std::uint32_t ranks = 1;
  std::uint32_t threads_per_rank = 1;
};

/// The single writer of a store (MPI rank 0 or the only process).
/// Thread-safety: one thread at a time.
class ResultStore {
 public:
  /// Opens `dir` for a run of `manifest`. A new or empty folder becomes a new store. An existing
  /// store is continued only with `resume` and only when its manifest has the same fingerprint,
  /// method, seed and parameters text; anything else is refused and the store is left untouched.
  /// A parameter mismatch names the first differing key (in key order) with both values; a store
  /// without recorded parameters (older topomorph) is refused for a run that has them, and the
  /// other way round, since neither side can show the parameter sets are the same.
  /// \throw StoreError naming the folder and the mismatch; CannotCreate when the folder cannot be made
  [[nodiscard]] static ResultStore open(const std::filesystem::path& dir, RunManifest manifest, bool resume);

  [[nodiscard]] const RunManifest& manifest() const { return manifest_; }
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  [[nodiscard]] std::uint64_t pair_total() const { return pair_count(manifest_.shapes.size()); }
  [[nodiscard]] bool is_committed(std::uint64_t pair) const { return committed_[pair]; }
  [[nodiscard]] std::uint64_t committed_count() const { return committed_count_; }
  [[nodiscard]] std::uint64_t batch_count() const { return batches_.size(); }

  /// Writes `batch` as one immutable batch file and journals it; on return it survives kill -9.
  /// \pre every pair valid and not yet committed
  /// \throw IoError / CannotCreate (disk full, unwritable folder): nothing of the batch counts and
  ///        earlier batches are untouched
  void commit(std::vector<PairResult> batch);

  /// Writes results.h5 (and timing.h5) from every committed batch, each under a temporary name
  /// then renamed. The tables are merged `window_pairs` canonical pairs at a time (0 = 2^20); the
  /// bytes written do not depend on it. \throw IoError
  void consolidate(const RunTiming& timing, std::size_t window_pairs = 0) const;

 private:
  ResultStore() = default;
  std::filesystem::path dir_;
  RunManifest manifest_;
  std::vector<bool> committed_;
  std::uint64_t committed_count_ = 0;
  std::vector<std::string> batches_;  ///< journaled batch file names, in commit order
  std::uint64_t next_seq_ = 0;
};

// ---- reading -------------------------------------------------------------------------------------

/// What `topomorph store info` shows.
struct StoreInfo {
  RunManifest manifest;
  std::string fingerprint;
  std::uint64_t pair_total = 0;
  std::uint64_t pairs_committed = 0;  ///< per the journal
  std::uint64_t pairs_failed = 0;
  std::uint64_t batches = 0;
  bool has_results = false;         ///< results.h5 exists
  std::uint64_t results_pairs = 0;  ///< pairs consolidated into results.h5
  std::optional<RunTiming> timing;
};

/// \throw MissingInput when `dir` holds no store; StoreError when it is damaged or of another version
[[nodiscard]] StoreInfo read_store_info(const std::filesystem::path& dir);

/// Problems `topomorph store check` found (empty = consistent), and what it looked at.
struct StoreCheck {
  std::vector<std::string> problems;
  std::vector<std::string> notes;  ///< harmless findings (orphan batch files, stale results.h5)
  std::uint64_t pairs_checked = 0;
  std::uint64_t batches_checked = 0;
};

/// Verifies the journal against the batch files (hashes, no pair twice, CSR ranges, energies) and
/// results.h5 against the batches (every committed pair present with its correspondence, matrices
/// equal to the pair rows and symmetric). \throw MissingInput when `dir` holds no store
[[nodiscard]] StoreCheck check_store(const std::filesystem::path& dir);

/// The consolidated matrices. \throw MissingInput when results.h5 is absent
struct DistanceTable {
  std::vector<std::string> names;
  std::vector<double> distance;         ///< n × n, row-major
  std::vector<double> directed_energy;  ///< n × n, row-major
};
[[nodiscard]] DistanceTable read_distances(const std::filesystem::path& dir);

/// One pair's record from results.h5 (either order of i, j), or nullopt when not computed.
[[nodiscard]] std::optional<PairResult> read_pair(const std::filesystem::path& dir, std::uint32_t i, std::uint32_t j);

}  // namespace topomorph::storage
