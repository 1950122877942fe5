// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph store check` — every file of a store verified against the journal's hashes
// before it is parsed, then every record and table checked for consistency.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace topomorph::storage {

/// Problems found (empty = consistent), and what was looked at.
struct StoreCheck {
  std::vector<std::string> problems;
  std::vector<std::string> notes;  ///< harmless findings (orphan batch files, stale results.h5)
  std::uint64_t pairs_checked = 0;
  std::uint64_t batches_checked = 0;
  bool analysis_checked = false;  ///< the store has an analysis run (checked by check_analysis)
};

/// Verifies the manifest (fingerprints of its content), every journaled batch (present, its hash,
/// its run, each record decodable and for its own pair, no pair twice, energies finite for ok
/// pairs, part ids within the shapes, failed pairs with a message), and results.h5 and timing.h5
/// (hash first; then: attributes and shapes equal to the manifest, every committed pair in
/// canonical order, CSR ranges contiguous, row_offsets, matrices equal to the pair rows and NaN
/// elsewhere), and the analysis run when there is one (analysis_check.h; its problems start with
/// "analysis: "). \throw MissingInput when `dir` holds no store
[[nodiscard]] StoreCheck check_store(const std::filesystem::path& dir);

}  // namespace topomorph::storage
