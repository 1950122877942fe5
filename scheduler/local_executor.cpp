// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the oneTBB executor inside one process.
#include "scheduler/local_executor.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace topomorph::scheduler {

std::size_t available_cores() { return static_cast<std::size_t>(tbb::info::default_concurrency()); }

namespace {
/// What oneTBB will actually run: an arena asking for more threads than the process-wide limit
/// (the cores of the affinity mask, or a tbb::global_control) gets no more than the limit.
std::size_t effective_threads(std::size_t requested) {
  const auto limit = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  const std::size_t wanted = requested == 0 ? available_cores() : requested;
  return std::max<std::size_t>(1, std::min(wanted, limit));
}
}  // namespace

struct LocalExecutor::Arena {
  tbb::task_arena arena;
};

LocalExecutor::LocalExecutor(std::size_t threads)
    : threads_(effective_threads(threads)), arena_(std::make_unique<Arena>(Arena{tbb::task_arena(static_cast<int>(threads_))})) {}

LocalExecutor::~LocalExecutor() = default;

void LocalExecutor::for_each_index(std::size_t count, const std::function<void(std::size_t)>& body) const {
  arena_->arena.execute([&] {
    // Grain 1: task costs differ by 100x, so let TBB steal single tasks.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
    });
  });
}

}  // namespace topomorph::scheduler
