// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one blending path (thesis §4.4.5): the in-betweens of one order, filtered and scored.
#pragma once

#include <cstdint>
#include <vector>

#include "core/blend/blend_order.h"
#include "core/blend/blend_plan.h"
#include "core/blend/inbetween.h"
#include "core/blend/inbetween_descriptor.h"

namespace topomorph {

/// How paths are sampled (thesis §4.4.5, §4.4.7: 20 paths per batch, b* in-betweens each, k distinct).
struct BlendOptions {
  std::size_t paths = 20;       ///< N paths per pair (path 0 default, 1 reversed, the rest random)
  std::size_t inbetweens = 20;  ///< b* in-betweens per path, at t = (j + 1) / (b* + 1); may exceed the op count
  std::size_t distinct = 4;     ///< k distinct in-betweens per pair (k-medoids); 0 = none
  bool filter = true;           ///< drop in-betweens the hard thresholds reject (thesis §4.4.6)
  bool keep_rejected = false;   ///< keep rejected in-betweens (marked by their scores) instead of dropping them
  /// Compute the descriptor of each kept in-between in blend_path (a worker spreading the distinct
  /// selection's work); otherwise select_distinct_inbetweens computes the missing ones.
  bool describe = false;
  DescriptorOptions descriptor{};  ///< distance of the distinct selection
  BlendPlanOptions plan{};         ///< used when sample_blend_paths prepares the plan itself
};

/// One path: its order, the kept in-betweens, and what the filters did.
struct BlendPath {
  std::size_t index = 0;
  std::uint64_t seed = 0;  ///< the path seed it was sampled with (unused by paths 0 and 1)
  BlendOrder order;
  std::vector<InBetween> inbetweens;  ///< ascending t; kept ones (all sampled with keep_rejected)
  std::size_t sampled = 0;
  std::size_t kept = 0;
  std::size_t rejected_global = 0;  ///< in-betweens failing each filter (one may fail several)
  std::size_t rejected_group = 0;
  std::size_t rejected_contact = 0;
  /// The code's path score in mean form: 1 − max over the three criteria of the mean over sampled
  /// in-betweens of (1 − criterion score); 1 for a path whose every in-between is perfect.
  double score = 1.0;
};

/// Samples one path of a prepared pair: its order (path_order(plan, path_index, path_seed)), b*
/// in-betweens, each filtered and scored (kept ones get their descriptor with options.describe). The
/// result depends
/// only on (plan, path_index, path_seed, options), never on other paths, so a scheduler may run the
/// paths of a pair anywhere. Thread-safe (the plan is only read).
/// Cost: about b* × (parts × controls + filter samples²); ~1-10 ms for 12-24 parts with b* = 20.
[[nodiscard]] BlendPath blend_path(const BlendPlan& plan, std::size_t path_index, std::uint64_t path_seed,
                                   const BlendOptions& options);

/// The same along a given order. \throw NotFound / InvalidInput for a malformed order.
[[nodiscard]] BlendPath blend_path(const BlendPlan& plan, const BlendOrder& order, std::size_t path_index,
                                   const BlendOptions& options);

/// Path indices best first: higher score, then more kept in-betweens, then lower index (the code sorts
/// worst first; the thesis presents the top-ranked paths).
[[nodiscard]] std::vector<std::size_t> rank_paths(const std::vector<BlendPath>& paths);

}  // namespace topomorph
