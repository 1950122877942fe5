// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the oneTBB executor inside one process (Taskflow: *what* runs is a task list, *how*
// it runs is this executor).
#pragma once

#include <concepts>
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

namespace topomorph::scheduler {

/// Any callable that turns one task into one record.
template <typename Runner, typename Task>
concept TaskRunner = std::invocable<const Runner&, const Task&>;

/// Runs tasks on a fixed number of oneTBB workers.
/// Thread-safety: one executor may be used from one thread at a time; runners are called
/// concurrently and must only read shared inputs.
class LocalExecutor {
 public:
  /// threads == 0 means every core this process may run on (the affinity mask, as TBB sees it).
  /// A request beyond oneTBB's process-wide limit (tbb::global_control max_allowed_parallelism,
  /// by default those cores) is capped to it.
  explicit LocalExecutor(std::size_t threads = 0);
  ~LocalExecutor();
  LocalExecutor(const LocalExecutor&) = delete;
  LocalExecutor& operator=(const LocalExecutor&) = delete;
  /// The threads actually used (after the cap), as reports must state them.
  [[nodiscard]] std::size_t threads() const { return threads_; }

  /// Runs `body(i)` for i in [0, count) on the workers and waits for all of them. The arena is
  /// the executor's own, made once, so many short loops (consolidation deflates a few chunks per
  /// call) do not pay for a new arena and its workers' joining each time.
  void for_each_index(std::size_t count, const std::function<void(std::size_t)>& body) const;

  /// Records of every task, in task order whatever the thread count (so results are identical).
  template <typename Task, TaskRunner<Task> Runner>
  [[nodiscard]] auto map(const std::vector<Task>& tasks, const Runner& runner) const {
    using Record = std::invoke_result_t<const Runner&, const Task&>;
    std::vector<Record> records(tasks.size());
    for_each_index(tasks.size(), [&](std::size_t i) { records[i] = runner(tasks[i]); });
    return records;
  }

 private:
  std::size_t threads_;
  struct Arena;  ///< the oneTBB arena (local_executor.cpp)
  std::unique_ptr<Arena> arena_;
};

/// Cores available to this process (respects the affinity mask, e.g. mpirun binding).
[[nodiscard]] std::size_t available_cores();

}  // namespace topomorph::scheduler
