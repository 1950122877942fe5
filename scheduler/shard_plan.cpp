// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: sharding plans.
#include "scheduler/shard_plan.h"

#include <algorithm>

#include "core/common/errors.h"
#include "core/common/pair_index.h"

namespace topomorph::scheduler {

std::vector<std::uint64_t> CostOrder::take() {
  std::vector<std::uint64_t> out;
  for (auto& [cost, tasks] : by_cost_) {
    out.insert(out.end(), tasks.begin(), tasks.end());
    tasks = {};
  }
  by_cost_.clear();
  return out;
}

ShardPlan make_shard_plan(const std::vector<std::uint64_t>& tasks, std::uint64_t task_total, std::size_t shard_size) {
  TOPOMORPH_CHECK(shard_size >= 1, "shard size must be at least 1");
  ShardPlan plan;
  plan.task_total = task_total;
  for (std::size_t s = 0; s < tasks.size(); s += shard_size) {
    Shard shard{ShardId(plan.shards.size()), {}};
    const std::size_t end = std::min(tasks.size(), s + shard_size);
    shard.tasks.assign(tasks.begin() + static_cast<std::ptrdiff_t>(s), tasks.begin() + static_cast<std::ptrdiff_t>(end));
    plan.task_planned += shard.tasks.size();
    plan.shards.push_back(std::move(shard));
  }
  return plan;
}

ShardPlan make_all_pairs_plan(const std::vector<std::uint32_t>& part_counts, const AllPairsPlanOptions& options,
                              const std::function<bool(std::uint64_t)>& is_done) {
  TOPOMORPH_CHECK(options.shard_size >= 1, "shard size must be at least 1");
  const std::uint64_t n = part_counts.size();
  const std::uint64_t total = pair_count(n);
  const std::uint64_t last = options.limit_pairs == 0 ? total : std::min(total, options.limit_pairs);
  CostOrder order;
  // Canonical order is (i, j) row by row, so walking i < j adds pairs in ascending index.
  std::uint64_t k = 0;
  for (std::uint64_t i = 0; i < n && k < last; ++i)
    for (std::uint64_t j = i + 1; j < n && k < last; ++j, ++k) {
      if (is_done && is_done(k)) continue;
      // GeoTopo's beam search grows with both part counts; their product ranks pairs well enough.
      order.add(k, static_cast<std::uint64_t>(part_counts[i]) * part_counts[j]);
    }
  return make_shard_plan(order.take(), total, options.shard_size);
}

}  // namespace topomorph::scheduler
