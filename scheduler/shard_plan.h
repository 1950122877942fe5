// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: sharding plans — *what* runs, apart from *how* (LocalExecutor, the task dispatcher).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "core/common/ids.h"

namespace topomorph::scheduler {

/// One unit of dispatch: a few tasks, named by their 64-bit task ids (a task's seed derives from
/// its id alone, so it never depends on the plan).
struct Shard {
  ShardId id;
  std::vector<std::uint64_t> tasks;
};

/// Every task still to run, cut into shards in dispatch order.
struct ShardPlan {
  std::uint64_t task_total = 0;    ///< tasks of the whole run (done or not)
  std::uint64_t task_planned = 0;  ///< sum of shard sizes
  std::vector<Shard> shards;
};

/// Orders tasks most expensive first (ties: the order they were added) with 8 bytes per task plus
/// one list per distinct cost, so plans of 10⁸ tasks fit rank 0's memory.
class CostOrder {
 public:
  void add(std::uint64_t task, std::uint64_t cost) { by_cost_[cost].push_back(task); }
  /// Every task added, most expensive first; leaves the order empty.
  [[nodiscard]] std::vector<std::uint64_t> take();

 private:
  std::map<std::uint64_t, std::vector<std::uint64_t>, std::greater<>> by_cost_;
};

/// Cuts `tasks` (in dispatch order) into consecutive shards of `shard_size`. \pre shard_size ≥ 1
[[nodiscard]] ShardPlan make_shard_plan(const std::vector<std::uint64_t>& tasks, std::uint64_t task_total,
                                        std::size_t shard_size);

struct AllPairsPlanOptions {
  std::size_t shard_size = 8;     ///< pairs per shard (≥ 1)
  std::uint64_t limit_pairs = 0;  ///< 0 = all pairs; else only the first N pairs in canonical order
};

/// Plans the unordered pairs i < j (task id = canonical pair index, core/common/pair_index.h) of
/// shapes with `part_counts` that `is_done` does not report. Pairs are ordered by estimated cost
/// p_i · p_j (descending; ties by pair index), so the 100× expensive pairs start first and the tail
/// is short. The order depends only on the part counts. \pre shard_size ≥ 1
[[nodiscard]] ShardPlan make_all_pairs_plan(const std::vector<std::uint32_t>& part_counts, const AllPairsPlanOptions& options,
                                            const std::function<bool(std::uint64_t)>& is_done = {});

}  // namespace topomorph::scheduler
