// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blending of one pair (thesis §4.4): prepare once, sample N paths of b* in-betweens,
// filter, rank, and pick the k distinct in-betweens.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/blend/blend_path.h"
#include "core/blend/blend_plan.h"
#include "core/blend/select_distinct.h"
#include "core/common/rng.h"

namespace topomorph {

/// All paths of one pair.
struct BlendResult {
  std::shared_ptr<const BlendPlan> plan;
  std::vector<BlendPath> paths;        ///< by path index 0 … N−1
  std::vector<std::size_t> ranking;    ///< path indices, best first (rank_paths)
  std::vector<InBetweenRef> distinct;  ///< the k distinct kept in-betweens (select_distinct_inbetweens)
};

/// Blends a pair: prepare_blend(source, target, correspondence, options.plan), then for p = 0 … N−1
/// blend_path(plan, p, task_seed(seed, p), options), then ranking and distinct selection.
/// Deterministic in `seed`; path p's result does not depend on which other paths are computed.
/// \throw as BlendPlan's constructor.
[[nodiscard]] BlendResult sample_blend_paths(const StructureGraph& source, const StructureGraph& target,
                                             const Correspondence& correspondence, const BlendOptions& options,
                                             std::uint64_t seed);

/// The same on a plan prepared by the caller (options.plan is then ignored).
[[nodiscard]] BlendResult sample_blend_paths(std::shared_ptr<const BlendPlan> plan, const BlendOptions& options,
                                             std::uint64_t seed);

/// The seed of path p of a pair blended with `seed` (what sample_blend_paths passes to blend_path).
[[nodiscard]] constexpr std::uint64_t path_seed(std::uint64_t seed, std::size_t path) { return task_seed(seed, path); }

}  // namespace topomorph
