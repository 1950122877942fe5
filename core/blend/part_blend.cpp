// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: user-controlled part blending.
#include "core/blend/part_blend.h"

#include <algorithm>

#include "core/common/errors.h"

namespace topomorph {

BlendOrder part_blend_order(const BlendPlan& plan, std::span<const PartId> source_parts) {
  std::vector<BlendOpId> ops;
  for (PartId p : source_parts) {
    if (!plan.source().parts.contains(p))
      throw NotFound("part blending: source '" + plan.source().name + "' has no part " + std::to_string(p.value) + " (it has " +
                     std::to_string(plan.source().part_count()) + ")");
    const BlendOpId op = plan.op_of(plan.graph().node_of_source_part[p]);
    if (plan.ops()[op].kind == BlendOpKind::Grow) continue;
    if (std::find(ops.begin(), ops.end(), op) == ops.end()) ops.push_back(op);
  }
  std::sort(ops.begin(), ops.end());
  BlendOrder order;
  if (!ops.empty()) order.slots.push_back(std::move(ops));
  return order;
}

InBetween blend_parts(const BlendPlan& plan, std::span<const PartId> source_parts, double t) {
  return evaluate_inbetween(plan, part_blend_order(plan, source_parts), t, BlendAnchor::Pinned);
}

}  // namespace topomorph
