// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the all-pairs sharding plan.
#include "scheduler/shard_plan.h"

#include <algorithm>

#include "core/common/errors.h"
#include "storage/result_store.h"

namespace topomorph::scheduler {

ShardPlan make_shard_plan(const std::vector<std::uint32_t>& part_counts, const ShardPlanOptions& options,
                          const std::function<bool(std::uint64_t)>& is_done) {
  TOPOMORPH_CHECK(options.shard_size >= 1, "shard size must be at least 1");
  ShardPlan plan;
  const std::uint64_t n = part_counts.size();
  plan.shape_count = n;
  plan.pair_total = storage::pair_count(n);
  const std::uint64_t last = options.limit_pairs == 0 ? plan.pair_total : std::min(plan.pair_total, options.limit_pairs);
  struct Item {
    std::uint64_t cost;
    std::uint64_t pair;
  };
  std::vector<Item> items;
  for (std::uint64_t k = 0; k < last; ++k) {
    if (is_done && is_done(k)) continue;
    const auto [i, j] = storage::pair_at(k, n);
    // GeoTopo's beam search grows with both part counts; their product ranks pairs well enough.
    items.push_back({static_cast<std::uint64_t>(part_counts[i]) * part_counts[j], k});
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.cost > b.cost; });
  for (std::size_t s = 0; s < items.size(); s += options.shard_size) {
    Shard shard{ShardId(plan.shards.size()), {}};
    for (std::size_t k = s; k < std::min(items.size(), s + options.shard_size); ++k) shard.pairs.push_back(items[k].pair);
    plan.pair_planned += shard.pairs.size();
    plan.shards.push_back(std::move(shard));
  }
  return plan;
}

}  // namespace topomorph::scheduler
