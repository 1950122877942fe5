// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the all-pairs sharding plan — *what* runs, apart from *how* (LocalExecutor, MpiDispatcher).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/common/ids.h"

namespace topomorph::scheduler {

/// One unit of dispatch: a few unordered pairs, named by their canonical pair index
/// (storage::pair_index), which is also the pair's TaskId, so a pair's seed never depends on the plan.
struct Shard {
  ShardId id;
  std::vector<std::uint64_t> pairs;
};

/// Every pair still to compute, cut into shards, most expensive first.
struct ShardPlan {
  std::uint64_t shape_count = 0;
  std::uint64_t pair_total = 0;    ///< n(n-1)/2
  std::uint64_t pair_planned = 0;  ///< sum of shard sizes
  std::vector<Shard> shards;
};

struct ShardPlanOptions {
  std::size_t shard_size = 8;     ///< pairs per shard (≥ 1)
  std::uint64_t limit_pairs = 0;  ///< 0 = all pairs; else only the first N pairs in canonical order
};

/// Plans all pairs i < j of shapes with `part_counts` (n entries) that `is_done` does not report.
/// Pairs are ordered by estimated cost p_i · p_j (descending; ties by pair index) and cut into
/// consecutive shards, so the 100× expensive pairs start first and the tail is short. The order
/// depends only on the part counts. \pre shard_size ≥ 1
[[nodiscard]] ShardPlan make_shard_plan(const std::vector<std::uint32_t>& part_counts, const ShardPlanOptions& options,
                                        const std::function<bool(std::uint64_t)>& is_done = {});

}  // namespace topomorph::scheduler
