// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blend runs of a served RESULTS folder (RESULTS/blends/<RUN>/, each written by
// `topomorph blend SRC TGT --out RESULTS/blends/<RUN>`), as the query service reads them.
//
// Runs are read only through storage::BlendReader, and only in open_run_pair(): the one place that
// opens the run of a pair. A run is served once it has published blends.h5; a republished file
// (its size or mtime changed) is opened again on the next rescan(). Readers are opened on first
// use and kept: BlendReader is not thread-safe, so every reader has its own mutex (the HDF5 library
// Debian ships is built thread-safe and serialises its own calls).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "storage/blend_reader.h"

namespace topomorph::engine {

/// The folder of RESULTS that holds blend runs, one folder per run.
inline constexpr const char* kBlendRunsDir = "blends";

/// Opens the blend run in `dir` for the pair source → target (shape names).
/// \throw NotFound when the run does not blend that pair; MissingInput / StoreError from opening
[[nodiscard]] storage::BlendReader open_run_pair(const std::filesystem::path& dir, const std::string& source,
                                                 const std::string& target);

/// One run's reader for one pair; lock `mutex` around every call on `reader`.
struct BlendRunPair {
  std::string run;  ///< the run's folder name under RESULTS/blends/ (never a server path)
  mutable std::mutex mutex;
  storage::BlendReader reader;
  BlendRunPair(std::string r, storage::BlendReader b) : run(std::move(r)), reader(std::move(b)) {}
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

  /// Looks at the folder again: runs published since are added, republished ones reopened on next
  /// use, removed ones dropped. Never throws (a damaged run is logged and left out).
  void rescan();

  /// True when at least one run has published its blends.h5.
  [[nodiscard]] bool any() const;

  /// The first run (by folder name) that blends source → target; nullptr when none does.
  /// \throw StoreError when a run that should hold the pair is damaged
  [[nodiscard]] std::shared_ptr<const BlendRunPair> find(const std::string& source, const std::string& target) const;

  /// Every published run, by folder name.
  [[nodiscard]] std::vector<BlendRunSummary> summaries() const;

 private:
  struct Run {
    std::string name;
    std::filesystem::path dir;
    std::string stamp;  ///< size@mtime of blends.h5
  };
  std::filesystem::path dir_;
  mutable std::mutex mutex_;  ///< guards runs_ and opened_
  std::vector<Run> runs_;
  /// (run, source, target) → its reader, or nullptr when that run does not blend the pair.
  mutable std::map<std::tuple<std::string, std::string, std::string>, std::shared_ptr<const BlendRunPair>> opened_;
  /// Run → its summary, read when the run was first seen at its stamp.
  mutable std::map<std::string, BlendRunSummary> summaries_;
};

}  // namespace topomorph::engine
