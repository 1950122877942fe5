// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: how plausible the in-betweens of a path are, by measures independent of the filters
// (issue 10 "Plausibility": blown up, non-finite, detached) next to what the filters rejected. The
// measuring code of `topomorph bench blend` and tests/bench/blend_quality.
#pragma once

#include <cstddef>

#include "core/blend/blend_path.h"
#include "core/blend/blend_plan.h"

namespace topomorph {

/// What counts as blown up and as detached.
struct BlendQualityOptions {
  /// Two parts touch when samples of their abstractions come within touch × ℓ (ℓ: BlendPlan::scale);
  /// detached = more touching-components than either input has at the same tolerance.
  double touch = 0.02;
  /// Blown up: the in-between's bounding-box diagonal exceeds this × the larger input's.
  double blown_factor = 1.5;
};

/// Counts over in-betweens (and, in the path columns, over paths having at least one such
/// in-between). Sums over pairs and paths with add().
struct BlendQualityTally {
  std::size_t pairs = 0, paths = 0, inbetweens = 0;
  std::size_t blown = 0, nonfinite = 0, detached = 0, invalid = 0;
  std::size_t rejected_global = 0, rejected_group = 0, rejected_contact = 0, rejected_any = 0;
  std::size_t paths_blown = 0, paths_detached = 0, paths_rejected = 0, paths_all_rejected = 0;
  std::size_t kept = 0;                           ///< in-betweens the filters keep, summed over paths
  std::size_t blown_kept = 0, detached_kept = 0;  ///< blown up / detached ones among the kept
  void add(const BlendQualityTally& o);
};

/// Connected components of a graph's parts, two parts touching when samples of theirs come within
/// `tolerance` (metres): the geometric connectivity, whatever the contact list says. Samples are at
/// most `tolerance` apart along each parameter direction (5-64 per direction), so a touching pair is
/// found within about 1.7 × tolerance at worst. Cost O(parts² · samples²) in the worst case, pruned
/// by bounding boxes.
[[nodiscard]] std::size_t touching_components(const StructureGraph& graph, double tolerance);

/// Measures the paths of one prepared pair against its inputs (computed once at construction).
class BlendQualityMeter {
 public:
  BlendQualityMeter(const BlendPlan& plan, const BlendQualityOptions& options = {});
  /// The tally of one path sampled with BlendOptions::keep_rejected (pairs = 0, paths = 1).
  [[nodiscard]] BlendQualityTally measure(const BlendPath& path) const;
  [[nodiscard]] std::size_t input_components() const { return input_components_; }

 private:
  BlendQualityOptions options_;
  double tolerance_ = 0.0;
  double blown_limit_ = 0.0;
  std::size_t input_components_ = 0;
};

}  // namespace topomorph
