// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the identity of an analysis run of a store — what it read and what it was asked —
// kept in RESULTS/analysis/manifest.json and inside analysis.h5 (result_schema.h, "the analysis run").
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace topomorph::storage {

/// What identifies an analysis run: the store state it read and everything it was asked. Kept in
/// analysis/manifest.json and, byte for byte, in analysis.h5's root attribute manifest_json.
struct AnalysisManifest {
  std::vector<std::string> analyses;  ///< schema::kAnalysis* names, sorted
  std::string distance;               ///< the collection distance of /distance/matrix (energy, mean-energy, covered)
  /// Every analysis parameter as canonical "key=value" lines, sorted by key (storage/run_parameters.h).
  std::string parameters;
  std::string collection_fingerprint;    ///< of the store's manifest
  std::string allpairs_run_fingerprint;  ///< of the store's manifest
  std::string method;                    ///< the all-pairs matcher
  std::uint64_t seed = 0;                ///< the all-pairs run seed
  std::uint32_t shape_count = 0;
  std::uint64_t pair_total = 0;     ///< n(n − 1)/2
  std::uint64_t source_pairs = 0;   ///< committed pairs the analysis read
  std::string source_results_hash;  ///< journaled hash of the results.h5 it read; empty when none was served
  std::string category_source;      ///< to_string(CategorySource)
  bool has_part_labels = false;
  std::string tool_version;

  [[nodiscard]] bool has(std::string_view analysis) const;
  bool operator==(const AnalysisManifest&) const = default;
};

/// The manifest.json text (format, schema version, run kind, then the fields above).
[[nodiscard]] std::string format_analysis_manifest(const AnalysisManifest& m);
/// Inverse of format_analysis_manifest. \throw StoreError naming `where` (malformed, other format or version)
[[nodiscard]] AnalysisManifest parse_analysis_manifest(std::string_view text, const std::string& where);

}  // namespace topomorph::storage
