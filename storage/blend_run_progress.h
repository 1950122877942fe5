// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the read-only view of a blend run that is still writing (or stopped before publishing
// blends.h5): its manifest, the whole lines of its journal and the batches they commit, so the query
// service serves the committed paths of a `topomorph blends` run while it runs (issue 13).
//
// Consistency with the writer (storage/batch_log.h): a batch counts once its journal line is whole,
// batch files are immutable once journaled, and the view never writes. refresh() reads the journal
// from the end of the last whole line it took in (a torn last line is left for the next refresh,
// never cut), verifies every new batch as StoreReader does (journal hash, run kind and fingerprint
// in its header, record count, each record's task id) and only then swaps in new per-pair
// snapshots. A snapshot (BlendPairProgress) is immutable: an answer built from one is a state after
// a whole number of committed batches, and never names a path that is not committed.
//
// Memory: per path its facts (BlendPathInfo, ~100 bytes plus its order), where its record is and
// its kept in-betweens summarised (40 bytes); kept in-betweens themselves (facts and graphs) are
// read from the batch file on demand.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/graph/structure_graph.h"
#include "storage/blend_reader.h"
#include "storage/blend_record.h"
#include "storage/blend_store.h"

namespace topomorph::storage {

/// What a path's kept in-betweens amount to (what ListBlendPaths shows), kept per committed path
/// so a listing reads no batch file.
struct BlendPathKept {
  std::uint32_t count = 0;  ///< kept in-betweens stored
  /// Largest deviation of each filter over them (units of ℓ; 0 = none or not checked).
  double global_symmetry = 0.0, group_symmetry = 0.0, contact = 0.0;
  bool operator==(const BlendPathKept&) const = default;
};

/// One pair of an unpublished blend run as committed at one moment. Immutable, so any number of
/// threads may read it at once (the on-demand reads open the batch file each time).
class BlendPairProgress {
 public:
  /// Where a committed path's record is: batch `batch` (index into the run's batch names), record
  /// `record` of it.
  struct RecordRef {
    std::uint32_t batch = 0;
    std::uint32_t record = 0;
  };

  BlendPairProgress(std::filesystem::path dir, std::shared_ptr<const std::vector<std::string>> batches, std::uint32_t pair,
                    std::string source, std::string target, std::string pair_error, std::uint32_t inbetweens_per_path,
                    std::vector<std::string> node_names, std::vector<BlendPathInfo> paths, std::vector<std::uint32_t> ranking,
                    std::vector<std::optional<RecordRef>> refs, std::vector<BlendPathKept> kept);

  [[nodiscard]] std::uint32_t pair_index() const { return pair_; }
  [[nodiscard]] const std::string& source_name() const { return source_; }
  [[nodiscard]] const std::string& target_name() const { return target_; }
  /// Why the pair cannot be blended (its manifest entry), "" when it can.
  [[nodiscard]] const std::string& pair_error() const { return pair_error_; }
  [[nodiscard]] std::uint32_t inbetweens_per_path() const { return inbetweens_per_path_; }
  /// The plan's augmented node names (what local_t is indexed by).
  [[nodiscard]] const std::vector<std::string>& node_names() const { return node_names_; }
  /// Every path of the pair by index; a path not committed yet has ok false, error "not computed"
  /// and rank 0xffffffff (as BlendReader shows a partial blends.h5).
  [[nodiscard]] const std::vector<BlendPathInfo>& paths() const { return paths_; }
  /// The committed paths, best first (the selector consolidation uses, over the committed ones).
  [[nodiscard]] const std::vector<std::uint32_t>& ranking() const { return ranking_; }
  [[nodiscard]] std::uint32_t committed() const { return static_cast<std::uint32_t>(ranking_.size()); }
  [[nodiscard]] bool is_committed(std::uint32_t path) const { return path < refs_.size() && refs_[path].has_value(); }
  /// Per path, where its record is (nullopt: not committed).
  [[nodiscard]] const std::vector<std::optional<RecordRef>>& refs() const { return refs_; }

  /// The kept in-betweens of `path` summarised (zero for a path not committed).
  /// \throw NotFound for a path out of range
  [[nodiscard]] const BlendPathKept& kept(std::uint32_t path) const;
  /// The committed record of `path`, read from its batch file.
  /// \throw NotFound naming the path when it is out of range or not committed; StoreError when the
  ///        batch can no longer be read (set aside by a resume) or its record is not that path
  [[nodiscard]] BlendRecord record(std::uint32_t path) const;
  /// The kept in-betweens of `path` (distinct is false: the distinct selection is made only when the
  /// run is consolidated); none for a path not committed. \throw NotFound for a path out of range
  [[nodiscard]] std::vector<BlendInBetweenInfo> inbetweens(std::uint32_t path) const;
  /// In-between `index` of `path`: its facts. \throw NotFound naming the path, the index and the
  /// kept indices (or that the path is not committed yet)
  [[nodiscard]] BlendInBetweenInfo inbetween_info(std::uint32_t path, std::uint32_t index) const;
  /// In-between `index` of `path`: its graph. \throw NotFound as inbetween_info
  [[nodiscard]] StructureGraph read_inbetween(std::uint32_t path, std::uint32_t index) const;

 private:
  [[nodiscard]] const BlendInBetweenRecord& find_kept(const BlendRecord& r, std::uint32_t index) const;
  std::filesystem::path dir_;
  std::shared_ptr<const std::vector<std::string>> batches_;
  std::uint32_t pair_ = 0;
  std::string source_, target_, pair_error_;
  std::uint32_t inbetweens_per_path_ = 0;
  std::vector<std::string> node_names_;
  std::vector<BlendPathInfo> paths_;
  std::vector<std::uint32_t> ranking_;
  std::vector<std::optional<RecordRef>> refs_;
  std::vector<BlendPathKept> kept_;
};

/// A blend run folder read while its writer runs. Thread-safety: one thread calls refresh(); every
/// const member may be called from other threads meanwhile (they copy a snapshot under a short lock).
class BlendRunProgress {
 public:
  /// Reads DIR/manifest.json and takes in every committed batch. `select` ranks a pair's committed
  /// paths (the selector consolidation uses; it gets the records without their in-betweens, and
  /// only its ranking is used). \throw MissingInput when DIR has no manifest yet; StoreError when the
  /// manifest, the journal or a committed batch is damaged
  [[nodiscard]] static std::unique_ptr<BlendRunProgress> open(const std::filesystem::path& dir, BlendSelector select);

  /// Takes in the batches journaled since the last call (a journal rewritten shorter by a resume is
  /// read again from its start). Returns true when anything new arrived.
  /// \throw StoreError when the journal or a new batch is damaged (the view is unchanged then)
  bool refresh();

  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  [[nodiscard]] const BlendManifest& manifest() const { return manifest_; }
  [[nodiscard]] std::uint64_t task_total() const { return manifest_.task_total(); }
  /// Paths committed (ok or failed) in the batches taken in.
  [[nodiscard]] std::uint64_t committed_count() const;
  /// True once the journal has a publish line for blends.h5 (the run is consolidated: read it with
  /// BlendReader from then on).
  [[nodiscard]] bool published() const;
  /// Index of the pair source → target (shape names), or nullopt when the run does not blend it.
  [[nodiscard]] std::optional<std::uint32_t> find_pair(const std::string& source, const std::string& target) const;
  /// The current snapshot of pair `pair`. \pre pair < manifest().pairs.size() (checked: NotFound)
  [[nodiscard]] std::shared_ptr<const BlendPairProgress> pair(std::uint32_t pair) const;
  /// Every pair as list_blend_pairs() lists a consolidated run (kept counts the committed paths).
  [[nodiscard]] std::vector<BlendPairSummary> pairs() const;

 private:
  BlendRunProgress() = default;
  std::filesystem::path dir_;
  BlendManifest manifest_;
  std::string fingerprint_;
  BlendSelector select_;
  mutable std::mutex mutex_;  ///< guards everything below
  std::uintmax_t journal_bytes_ = 0;
  bool published_ = false;
  std::uint64_t committed_ = 0;
  std::shared_ptr<const std::vector<std::string>> batches_;
  std::vector<std::shared_ptr<const BlendPairProgress>> pairs_;
};

}  // namespace topomorph::storage
