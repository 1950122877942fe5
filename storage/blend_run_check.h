// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blend runs of a result store (RESULTS/blends/<RUN>/) as `store info` and
// `store check` report them — what each holds, and every file verified against the journal's hashes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "storage/blend_reader.h"

namespace topomorph::storage {

/// The run folders under RESULTS/blends, sorted by name (none when the folder is absent).
[[nodiscard]] std::vector<std::filesystem::path> blend_run_dirs(const std::filesystem::path& results);

/// What one blend run holds.
struct BlendRunInfo {
  std::string name;  ///< the folder name
  std::filesystem::path dir;
  std::uint64_t pair_count = 0, paths_per_pair = 0, inbetweens_per_path = 0, seed = 0;
  std::uint64_t task_total = 0;         ///< pairs × paths
  std::uint64_t committed = 0;          ///< paths in journaled batches
  std::uint64_t batches = 0;            ///< journaled batches
  bool has_blends = false;              ///< blends.h5 present and verified against its publish line
  bool complete = false;                ///< blends.h5 holds every path
  std::uint64_t blends_bytes = 0;       ///< size of blends.h5
  std::uint64_t kept_inbetweens = 0;    ///< over all pairs (from blends.h5)
  std::string problem;                  ///< why blends.h5 is not served ("" when it is)
  std::vector<BlendPairSummary> pairs;  ///< from blends.h5 (empty without it)
};

/// \throw MissingInput when `dir` is no blend run; StoreError for a damaged manifest or journal
[[nodiscard]] BlendRunInfo read_blend_run_info(const std::filesystem::path& dir);

/// Verifies one blend run: its manifest (fingerprint of its content), every journaled batch
/// (present, its hash, its run, each record decodable and for its own task, no task twice or out of
/// range), and blends.h5 when present (hash first, then its pairs equal the manifest's and its
/// committed paths equal the journal's). Problems are prefixed "blend run NAME: ".
struct BlendRunCheck {
  std::vector<std::string> problems;
  std::uint64_t paths_checked = 0;
  std::uint64_t batches_checked = 0;
};
[[nodiscard]] BlendRunCheck check_blend_run(const std::filesystem::path& dir);

}  // namespace topomorph::storage
