// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the analysis part of `topomorph store check`.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace topomorph::storage {

/// What `store check` finds in a store's analysis.
struct AnalysisCheck {
  bool present = false;  ///< the store has an analysis folder
  std::vector<std::string> problems;
  std::vector<std::string> notes;  ///< harmless findings (computed from an earlier state of the store)
};

/// Verifies RESULTS/analysis: analysis.h5 against its journaled hash (before HDF5 parses it), its
/// manifest.json against the file's own copy, its identity against the store's manifest (collection
/// and run fingerprints, shapes), every table's layout (sizes, ids within range, CSR ranges
/// contiguous, paths from source to target), the distance matrix against the store's pairs (missing
/// exactly where the store has no ok pair; for energy and mean-energy equal to the stored energies,
/// for covered equal to the distance recomputed from the stored energies and uncovered shares), and
/// notes when the store has changed since (pairs committed, results.h5 republished).
/// \throw MissingInput when `results_dir` holds no store
[[nodiscard]] AnalysisCheck check_analysis(const std::filesystem::path& results_dir);

}  // namespace topomorph::storage
