// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blend task — one (pair, path) unit in, one result record out (issue 10). The plan
// of a pair is prepared once and shared read-only by all its paths, on any thread.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/blend/blend_path.h"
#include "core/blend/blend_plan.h"
#include "core/common/ids.h"

namespace topomorph::workers {

/// Everything besides the pair that determines a blend's records.
struct BlendParameters {
  std::uint64_t seed = 0;  ///< run seed; path p of pair q is sampled with task_seed(seed, blend_task_id(q, p))
  /// Paths per pair, b* in-betweens per path and the filters. `describe` is forced on (the kept
  /// in-betweens carry their descriptors, so the distinct selection never recomputes them) and
  /// `distinct` is the k of the whole pair, applied after all paths (select_distinct_inbetweens).
  BlendOptions options{};
};

/// One unit of work: path `path` of pair `pair`.
struct BlendTask {
  TaskId id;
  std::uint32_t pair = 0;
  std::uint32_t path = 0;
};

/// The task id of (pair, path) with `paths` paths per pair: pair · paths + path (64-bit, so
/// 10⁸ pairs × 100 paths fit). \pre path < paths
[[nodiscard]] constexpr TaskId blend_task_id(std::uint64_t pair, std::uint64_t path, std::uint64_t paths) {
  return TaskId(pair * paths + path);
}
/// Inverse of blend_task_id. \pre paths ≥ 1
[[nodiscard]] constexpr BlendTask blend_task_at(TaskId id, std::uint64_t paths) {
  return {id, static_cast<std::uint32_t>(id.value / paths), static_cast<std::uint32_t>(id.value % paths)};
}
/// The seed path `task` is sampled with.
[[nodiscard]] std::uint64_t blend_path_seed(const BlendParameters& parameters, const BlendTask& task);

/// A pair as its blend tasks read it: the plan, or why it could not be prepared. Immutable.
struct PreparedBlendPair {
  std::shared_ptr<const BlendPlan> plan;
  std::string error;  ///< set when preparation failed (every path of the pair fails with it)
};

/// Prepares a pair (prepare_blend with parameters.options.plan); never throws.
[[nodiscard]] PreparedBlendPair prepare_blend_pair(const StructureGraph& source, const StructureGraph& target,
                                                   const Correspondence& correspondence,
                                                   const BlendParameters& parameters) noexcept;

/// One path's result. Deterministic fields only, apart from `seconds`.
struct BlendPathRecord {
  BlendTask task;
  std::uint64_t seed = 0;  ///< the path seed (blend_path_seed)
  bool ok = false;
  std::string error;  ///< why the path failed (ok == false)
  BlendPath path;     ///< order, kept in-betweens (graphs, local t, deviations, descriptors), counts, score
  double seconds = 0.0;
};

/// Runs one path on a prepared pair: blend_path(plan, task.path, blend_path_seed(...), options with
/// describe on). Never throws: a failure is a record with its message. Thread-safe.
[[nodiscard]] BlendPathRecord run_blend_task(const BlendTask& task, const PreparedBlendPair& pair,
                                             const BlendParameters& parameters) noexcept;

}  // namespace topomorph::workers
