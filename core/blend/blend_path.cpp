// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one blending path.
#include "core/blend/blend_path.h"

#include <algorithm>
#include <numeric>

#include "core/blend/blend_evaluator.h"

namespace topomorph {

BlendPath blend_path(const BlendPlan& plan, std::size_t path_index, std::uint64_t path_seed, const BlendOptions& options) {
  BlendPath path = blend_path(plan, path_order(plan, path_index, path_seed), path_index, options);
  path.seed = path_seed;
  return path;
}

BlendPath blend_path(const BlendPlan& plan, const BlendOrder& order, std::size_t path_index, const BlendOptions& options) {
  BlendPath path;
  path.index = path_index;
  path.order = order;
  detail::BlendEvaluator evaluator(plan, order, BlendAnchor::Floor);
  DescriptorCache descriptors;
  double loss_global = 0.0, loss_group = 0.0, loss_contact = 0.0;
  const std::size_t b = options.inbetweens;
  for (std::size_t j = 0; j < b; ++j) {
    const double t = static_cast<double>(j + 1) / static_cast<double>(b + 1);
    evaluator.evaluate(t);
    const PlausibilityScores scores = evaluator.score();
    ++path.sampled;
    loss_global += 1.0 - scores.global_score();
    loss_group += 1.0 - scores.group_score();
    loss_contact += 1.0 - scores.contact_score();
    path.rejected_global += scores.global_rejected ? 1 : 0;
    path.rejected_group += scores.group_rejected ? 1 : 0;
    path.rejected_contact += scores.contact_rejected ? 1 : 0;
    const bool keep = !options.filter || scores.is_plausible();
    if (keep) ++path.kept;
    if (!keep && !options.keep_rejected) continue;
    InBetween ib = evaluator.emit(scores);
    ib.path = path_index;
    ib.index = j;
    if (keep && options.describe) ib.descriptor = describe_shape(ib.graph, descriptors);
    path.inbetweens.push_back(std::move(ib));
  }
  if (path.sampled > 0) {
    const double n = static_cast<double>(path.sampled);
    path.score = 1.0 - std::max({loss_global, loss_group, loss_contact}) / n;
  }
  return path;
}

std::vector<std::size_t> rank_paths(const std::vector<BlendPath>& paths) {
  std::vector<std::size_t> order(paths.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (paths[a].score != paths[b].score) return paths[a].score > paths[b].score;
    if (paths[a].kept != paths[b].kept) return paths[a].kept > paths[b].kept;
    return paths[a].index < paths[b].index;
  });
  return order;
}

}  // namespace topomorph
