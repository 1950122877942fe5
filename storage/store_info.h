// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what `topomorph store info` shows — a store's identity and how complete it is, from
// verified files only (the journal's counts are not taken on trust).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "storage/allpairs_manifest.h"
#include "storage/allpairs_store.h"
#include "storage/analysis_manifest.h"

namespace topomorph::storage {

struct StoreInfo {
  AllPairsManifest manifest;
  std::string fingerprint;
  std::uint64_t pair_total = 0;
  std::uint64_t pairs_committed = 0;  ///< pairs in verified batches (and in results.h5)
  std::uint64_t pairs_failed = 0;
  std::uint64_t batches = 0;              ///< verified journaled batches
  bool has_results = false;               ///< results.h5 exists and passed its hash check
  std::uint64_t results_pairs = 0;        ///< pairs consolidated into results.h5
  std::string results_problem;            ///< why results.h5 is not served (absent, damaged); empty when it is
  std::vector<std::string> lost_batches;  ///< journaled batches missing or damaged (a resume recomputes them)
  std::optional<RunTiming> timing;
  /// The analysis run (analysis.h5 verified against its journal), when the store has one.
  std::optional<AnalysisManifest> analysis;
  std::string analysis_problem;  ///< why the analysis folder cannot be served; empty when served or absent
  bool analysis_stale = false;   ///< computed from fewer pairs or an earlier results.h5 than served now
};

/// \throw MissingInput when `dir` holds no store; StoreError when its manifest or journal is
/// unreadable or of another version
[[nodiscard]] StoreInfo read_store_info(const std::filesystem::path& dir);

}  // namespace topomorph::storage
