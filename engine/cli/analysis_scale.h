// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the scale study of the collection analyses (issue 12: "Benchmark medoids, k-medoids,
// MDS and part clustering at n = 2,000"), shared by `topomorph bench analyze` and
// tests/bench/analyze_bench's `scale` mode: each analysis on the synthetic workload of
// core/synthetic/scale_workload.h in a forked child (its own peak RSS), twice, with result digests
// compared; optionally `topomorph analyze` end to end on a synthetic store of the same workload.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/collection/part_clusters.h"
#include "core/collection/part_graph.h"

namespace topomorph::engine {

struct AnalysisScaleOptions {
  std::size_t shapes = 2000;
  std::uint64_t seed = 12;
  MarkovClusteringOptions mcl{};
  std::size_t links_per_part = PartGraphOptions{}.links_per_part;
  bool parts_only = false;  ///< only the part clustering step
  /// Also write a store of the workload (every pair's energies from the matrix, its part pairs from
  /// the stream) under `work` and run the whole `analyze` on it: the command as users run it.
  bool store = false;
  std::filesystem::path work;  ///< scratch folder of the store (required with `store`)
};

/// One measured step.
struct ScaleStep {
  std::string name;
  double seconds = 0;        ///< the step itself
  double input_seconds = 0;  ///< building its input (the matrix, or streaming the pairs into the part graph)
  double peak_mib = 0;       ///< peak resident memory of the child that ran it, input included
  std::uint64_t digest = 0;  ///< of its result
  bool repeatable = false;   ///< the second run gave the same digest
  std::string note;          ///< what it found
};

/// Runs the study; `on_step` sees each step as it finishes (for live tables).
/// \throw Error when a child fails (its message included)
[[nodiscard]] std::vector<ScaleStep> run_analysis_scale(const AnalysisScaleOptions& options,
                                                        const std::function<void(const ScaleStep&)>& on_step = {});

/// The table of a study: a header, then one line per step (`scale_table_line`).
[[nodiscard]] std::string scale_table_header(const AnalysisScaleOptions& options);
[[nodiscard]] std::string scale_table_line(const ScaleStep& step);

}  // namespace topomorph::engine
