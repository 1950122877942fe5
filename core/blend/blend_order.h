// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the orders a pair's ops run in (thesis §4.4.5 "Stochastic sampling"; ALGORITHM-NOTES
// "Random paths = permutations of the default schedule's start-time slots").
#pragma once

#include <cstdint>

#include "core/blend/blend_plan.h"

namespace topomorph {

/// Path 0: the default schedule — one op per slot in BlendPlan::default_rank order (shrink, then
/// morph / split / merge, then grow; sheets before curves by descending valence), a deterministic
/// in-between at every t.
[[nodiscard]] BlendOrder default_blend_order(const BlendPlan& plan);

/// Path 1: the default schedule's slots in reverse (the code's reversedSchedule).
[[nodiscard]] BlendOrder reversed_blend_order(const BlendPlan& plan);

/// A seeded random permutation of the default schedule's start slots (ops that start together move
/// together; Fisher-Yates on the explicit generator).
[[nodiscard]] BlendOrder random_blend_order(const BlendPlan& plan, std::uint64_t seed);

/// The order of path `path_index`: 0 default, 1 reversed, else random_blend_order(path_seed). The
/// seed is used for paths ≥ 2 only.
[[nodiscard]] BlendOrder path_order(const BlendPlan& plan, std::size_t path_index, std::uint64_t path_seed);

/// Every order is repaired to respect the plan's dependencies (a grow seeded on a grown, split or
/// merged part after that op; a shrink before its seed's op): slots are taken in the given
/// preference, each at the first moment its dependencies allow. Exposed for callers building their
/// own preference (lower = earlier).
[[nodiscard]] BlendOrder order_by_preference(const BlendPlan& plan, const std::vector<std::size_t>& preference);

/// \throw NotFound for an op id the plan lacks; InvalidInput for an op in two slots or an empty slot.
void check_order(const BlendPlan& plan, const BlendOrder& order);

}  // namespace topomorph
