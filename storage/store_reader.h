// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the read side of a store, opened once and kept open (what `store` commands, analyses
// and the query service read through). It serves the consolidated results.h5 — verified against
// its journaled hash before HDF5 parses it — plus every batch committed after it, so a run that is
// still writing shows its committed pairs (and only those) after refresh().
//
// Memory: the distance matrix (8n² bytes: 800 MB at n = 10⁴), row offsets, and for a partial
// results.h5 a bit per pair; batches newer than results.h5 are indexed at 16 bytes per pair and
// read on demand. Correspondence rows are read from the open datasets (chunk-cached).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "storage/allpairs_manifest.h"
#include "storage/pair_record.h"

namespace topomorph::storage {

/// Thread-safety: every const member may be called from many threads at once; refresh() may run
/// concurrently with them: it reads new batches without a lock and takes an exclusive lock only to
/// add them, so every answer reflects a state after some whole number of committed batches.
class StoreReader {
 public:
  struct Options {
    /// Verify results.h5 against its journaled hash at open and on every new publish (a full read
    /// of the file). A file that fails is not parsed: the reader serves from the batches instead.
    bool verify_results = true;
    /// Leave out committed batches that are missing or fail their journal hash (listed in
    /// lost_batches()) instead of refusing to open; `store info` uses this to report damage.
    bool skip_damaged_batches = false;
  };

  /// \throw MissingInput when `dir` holds no store; StoreError when its manifest or journal is
  /// damaged or of another schema version
  [[nodiscard]] static std::unique_ptr<StoreReader> open(const std::filesystem::path& dir, const Options& options);
  [[nodiscard]] static std::unique_ptr<StoreReader> open(const std::filesystem::path& dir) { return open(dir, Options{}); }
  ~StoreReader();
  StoreReader(const StoreReader&) = delete;
  StoreReader& operator=(const StoreReader&) = delete;

  /// Looks at the journal again; batches committed since (and a newly published results.h5) are
  /// taken in. Returns true when anything new arrived. One thread refreshes; queries may run
  /// meanwhile. \throw StoreError when the journal or a new batch is damaged (nothing changes then)
  bool refresh();

  [[nodiscard]] const std::filesystem::path& dir() const;
  [[nodiscard]] const AllPairsManifest& manifest() const;
  [[nodiscard]] std::uint32_t shape_count() const;
  /// Shape id of a name. \throw NotFound naming the store and the name
  [[nodiscard]] std::uint32_t shape_id(const std::string& name) const;

  [[nodiscard]] std::uint64_t pair_total() const;
  /// Pairs visible now (results.h5 and later batches).
  [[nodiscard]] std::uint64_t pairs_committed() const;
  [[nodiscard]] std::uint64_t pairs_failed() const;
  /// True when results.h5 exists, passed verification and is being served.
  [[nodiscard]] bool has_results() const;
  /// Why results.h5 is not served (absent, or failed verification), empty when it is.
  [[nodiscard]] std::string results_problem() const;
  /// Pairs results.h5 holds (0 without it).
  [[nodiscard]] std::uint64_t results_pairs() const;
  /// Committed batches served from their files (those newer than results.h5, or all without it).
  [[nodiscard]] std::size_t overlay_batches() const;
  /// Batches left out by Options::skip_damaged_batches, each with the reason.
  [[nodiscard]] std::vector<std::string> lost_batches() const;

  /// The pair's distance; NaN when not computed or failed; 0 on the diagonal. O(1).
  /// \pre i, j < shape_count() (checked: NotFound)
  [[nodiscard]] double distance(std::uint32_t i, std::uint32_t j) const;
  /// Row i of the distance matrix (n values). O(n).
  [[nodiscard]] std::vector<double> distance_row(std::uint32_t i) const;
  /// Energy of the search mapping shape i onto shape j; NaN when not computed. O(1) amortised.
  [[nodiscard]] double directed_energy(std::uint32_t i, std::uint32_t j) const;
  /// The record of pair (i, j) in either order (stored as i < j), or nullopt when not computed.
  /// O(1) lookups plus the pair's own rows. \throw NotFound for unknown ids, StoreError when damaged
  [[nodiscard]] std::optional<PairRecord> pair(std::uint32_t i, std::uint32_t j) const;
  /// Every computed pair (i, j) with j > i, ascending j: row i of the canonical pair order, the same
  /// records pair() gives. What analyses stream a store by: from results.h5 one read of the row's
  /// pair rows and one of each of its CSR ranges (O(row) memory), plus the row's pairs in newer
  /// batches. \throw NotFound for an unknown id, StoreError when damaged
  [[nodiscard]] std::vector<PairRecord> row_pairs(std::uint32_t i) const;

 private:
  struct Impl;
  explicit StoreReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace topomorph::storage
