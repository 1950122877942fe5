// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the orders a pair's ops run in.
#include "core/blend/blend_order.h"

#include <algorithm>
#include <numeric>

#include "core/common/errors.h"
#include "core/common/rng.h"

namespace topomorph {

BlendOrder order_by_preference(const BlendPlan& plan, const std::vector<std::size_t>& preference) {
  const std::size_t n = plan.ops().size();
  std::vector<std::size_t> waiting(n, 0);
  for (const OpDependency& d : plan.dependencies()) ++waiting[d.then.index()];
  std::vector<bool> done(n, false);
  BlendOrder order;
  for (std::size_t step = 0; step < n; ++step) {
    // The most preferred op whose predecessors have all run; if a cycle left none, the most
    // preferred remaining op (the plan drops cyclic dependencies, so this is a safeguard).
    std::size_t best = n;
    for (int pass = 0; pass < 2 && best == n; ++pass)
      for (std::size_t op = 0; op < n; ++op) {
        if (done[op] || (pass == 0 && waiting[op] > 0)) continue;
        if (best == n || preference[op] < preference[best]) best = op;
      }
    done[best] = true;
    order.slots.push_back({BlendOpId(best)});
    for (const OpDependency& d : plan.dependencies())
      if (d.first.index() == best && waiting[d.then.index()] > 0) --waiting[d.then.index()];
  }
  return order;
}

BlendOrder default_blend_order(const BlendPlan& plan) {
  std::vector<std::size_t> pref(plan.ops().size());
  for (BlendOpId op : plan.ops().ids()) pref[op.index()] = plan.default_rank(op);
  return order_by_preference(plan, pref);
}

BlendOrder reversed_blend_order(const BlendPlan& plan) {
  std::vector<std::size_t> pref(plan.ops().size());
  for (BlendOpId op : plan.ops().ids()) pref[op.index()] = plan.ops().size() - 1 - plan.default_rank(op);
  return order_by_preference(plan, pref);
}

BlendOrder random_blend_order(const BlendPlan& plan, std::uint64_t seed) {
  const BlendOrder base = default_blend_order(plan);
  std::vector<std::size_t> slot(base.slots.size());
  std::iota(slot.begin(), slot.end(), std::size_t{0});
  Rng rng(seed);
  for (std::size_t i = slot.size(); i > 1; --i)
    std::swap(slot[i - 1], slot[static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(i - 1)))]);
  std::vector<std::size_t> pref(plan.ops().size(), 0);
  for (std::size_t k = 0; k < slot.size(); ++k)
    for (BlendOpId op : base.slots[slot[k]]) pref[op.index()] = k;
  return order_by_preference(plan, pref);
}

BlendOrder path_order(const BlendPlan& plan, std::size_t path_index, std::uint64_t path_seed) {
  if (path_index == 0) return default_blend_order(plan);
  if (path_index == 1) return reversed_blend_order(plan);
  return random_blend_order(plan, path_seed);
}

void check_order(const BlendPlan& plan, const BlendOrder& order) {
  std::vector<bool> seen(plan.ops().size(), false);
  for (std::size_t k = 0; k < order.slots.size(); ++k) {
    if (order.slots[k].empty()) throw InvalidInput("blend order slot " + std::to_string(k) + " is empty");
    for (BlendOpId op : order.slots[k]) {
      if (!plan.ops().contains(op))
        throw NotFound("blend order slot " + std::to_string(k) + " names op " + std::to_string(op.value) + ", but the plan has " +
                       std::to_string(plan.ops().size()) + " ops");
      if (seen[op.index()]) throw InvalidInput("blend order names op " + std::to_string(op.value) + " twice");
      seen[op.index()] = true;
    }
  }
}

}  // namespace topomorph
