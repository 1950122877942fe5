// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blending of one pair.
#include "core/blend/sample_blend_paths.h"

namespace topomorph {

BlendResult sample_blend_paths(const StructureGraph& source, const StructureGraph& target, const Correspondence& correspondence,
                               const BlendOptions& options, std::uint64_t seed) {
  return sample_blend_paths(prepare_blend(source, target, correspondence, options.plan), options, seed);
}

BlendResult sample_blend_paths(std::shared_ptr<const BlendPlan> plan, const BlendOptions& options, std::uint64_t seed) {
  BlendResult result;
  result.plan = std::move(plan);
  result.paths.reserve(options.paths);
  for (std::size_t p = 0; p < options.paths; ++p)
    result.paths.push_back(blend_path(*result.plan, p, path_seed(seed, p), options));
  result.ranking = rank_paths(result.paths);
  result.distinct = select_distinct_inbetweens(result.paths, options.distinct, options.descriptor);
  return result;
}

}  // namespace topomorph
