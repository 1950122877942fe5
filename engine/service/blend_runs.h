// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blend runs of a served RESULTS folder (RESULTS/blends/<RUN>/, each written by
// `topomorph blend SRC TGT --out RESULTS/blends/<RUN>`), as the query service reads them.
//
// A published run (blends.h5 verified against its journal) is read through storage::BlendReader,
// opened only in open_run_pair(); a republished file (its size or mtime changed) is opened again on
// the next rescan(). Readers are opened on first use and kept: BlendReader is not thread-safe, so
// every reader has its own mutex (the HDF5 library Debian ships is built thread-safe and serialises
// its own calls). A run that has a manifest but no servable blends.h5 yet (`topomorph blends` still
// writing, or stopped) is served from storage::BlendRunProgress: every rescan() takes in the batches
// it committed since, so its committed paths appear without a restart and uncommitted ones never;
// once its blends.h5 is published and verified, the run switches to the BlendReader.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "storage/blend_reader.h"
#include "storage/blend_run_progress.h"

namespace topomorph::engine {

/// The folder of RESULTS that holds blend runs, one folder per run.
inline constexpr const char* kBlendRunsDir = "blends";

/// Opens the blend run in `dir` for the pair source → target (shape names).
/// \throw NotFound when the run does not blend that pair; MissingInput / StoreError from opening
[[nodiscard]] storage::BlendReader open_run_pair(const std::filesystem::path& dir, const std::string& source,
                                                 const std::string& target);

/// One pair of one run as the blend RPCs read it: from the published blends.h5 (a BlendReader,
/// serialised by an internal mutex) or, while the run is still writing, from an immutable snapshot
/// of its committed batches (storage::BlendPairProgress, read lock-free). Thread-safe.
class BlendRunPair {
 public:
  BlendRunPair(std::string r, storage::BlendReader b) : run(std::move(r)), reader_(std::move(b)) {}
  BlendRunPair(std::string r, std::shared_ptr<const storage::BlendPairProgress> p) : run(std::move(r)), progress_(std::move(p)) {}

  std::string run;  ///< the run's folder name under RESULTS/blends/ (never a server path)

  /// False while the run is still writing (answers come from its committed batches).
  [[nodiscard]] bool published() const { return reader_.has_value(); }
  /// Every path by index (paths not committed: ok false, error "not computed").
  [[nodiscard]] const std::vector<storage::BlendPathInfo>& paths() const;
  /// Committed path indices, best first.
  [[nodiscard]] const std::vector<std::uint32_t>& ranking() const;
  [[nodiscard]] const std::vector<std::string>& node_names() const;
  /// The kept in-betweens of `path` summarised (count, largest deviation per filter): from the
  /// snapshot while writing, from inbetweens() once published. \throw NotFound for an unknown path
  [[nodiscard]] storage::BlendPathKept kept(std::uint32_t path) const;
  /// As storage::BlendReader (\throw NotFound for an unknown path or in-between).
  [[nodiscard]] std::vector<storage::BlendInBetweenInfo> inbetweens(std::uint32_t path) const;
  [[nodiscard]] storage::BlendInBetweenInfo inbetween_info(std::uint32_t path, std::uint32_t index) const;
  [[nodiscard]] StructureGraph read_inbetween(std::uint32_t path, std::uint32_t index) const;

 private:
  mutable std::mutex mutex_;  ///< serialises calls on reader_ (its members are read-only after open)
  std::optional<storage::BlendReader> reader_;
  std::shared_ptr<const storage::BlendPairProgress> progress_;
};

/// What one run is, for ListRuns.
struct BlendRunSummary {
  std::string run;
  std::uint64_t pairs = 0;
  std::uint64_t paths_committed = 0, paths_total = 0;
  bool complete = false;
};

class BlendRuns {
 public:
  /// `blends_dir` = RESULTS/blends (it need not exist yet). Scans it once.
  explicit BlendRuns(std::filesystem::path blends_dir);

  /// Looks at the folder again: runs started or published since are added, republished ones
  /// reopened on next use, runs still writing take in their new batches, removed ones dropped.
  /// Never throws (a damaged run is logged and left out; a run still writing whose new batch cannot
  /// be read keeps serving its previous state).
  void rescan();

  /// True when at least one run is served (published, or still writing).
  [[nodiscard]] bool any() const;

  /// The first run (by folder name) that blends source → target; nullptr when none does.
  /// \throw StoreError when a run that should hold the pair is damaged
  [[nodiscard]] std::shared_ptr<const BlendRunPair> find(const std::string& source, const std::string& target) const;

  /// Every served run, by folder name (a run still writing: complete false).
  [[nodiscard]] std::vector<BlendRunSummary> summaries() const;

 private:
  struct Run {
    std::string name;
    std::filesystem::path dir;
    std::string stamp;  ///< size@mtime of blends.h5; empty while the run is served in progress
    /// The view of a run still writing (nullptr once published).
    std::shared_ptr<storage::BlendRunProgress> progress;
  };
  /// Logs `message` unless it is the last one logged for `run` (rescan runs every refresh).
  void warn_once(const std::string& run, const std::string& message);
  std::filesystem::path dir_;
  mutable std::mutex mutex_;  ///< guards runs_, opened_, summaries_ and warned_
  std::vector<Run> runs_;
  /// (run, source, target) → its reader, or nullptr when that run does not blend the pair.
  mutable std::map<std::tuple<std::string, std::string, std::string>, std::shared_ptr<const BlendRunPair>> opened_;
  /// Run → its summary, read when the run was first seen at its stamp.
  mutable std::map<std::string, BlendRunSummary> summaries_;
  std::map<std::string, std::string> warned_;  ///< run → the last warning logged for it
};

}  // namespace topomorph::engine
