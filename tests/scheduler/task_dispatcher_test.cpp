// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of scheduler/task_dispatcher.h beyond the stores it fills (all_pairs_test.cpp): the guided
// job size rank 0 hands a worker, how much a worker keeps queued, the share of rank 0's queue a
// worker gets at the end, and the CPU and idle seconds a run reports per rank.
#include "scheduler/task_dispatcher.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "scheduler/local_executor.h"

namespace topomorph::scheduler {
namespace {

double thread_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

/// Burns `seconds` of this thread's CPU.
void spin_cpu(double seconds) {
  const double start = thread_cpu_seconds();
  volatile double x = 0;
  while (thread_cpu_seconds() - start < seconds)
    for (int i = 0; i < 10000; ++i) x = x + 1e-9 * i;
}

TEST(DispatchJobSize, IsAShareOfTheRemainingTasksBetweenTwoAndEightPerThread) {
  // Early in a run: the cap, 8 tasks per thread of the asking rank.
  EXPECT_EQ(dispatch_job_size(100000, 1, 2), 8u);
  EXPECT_EQ(dispatch_job_size(100000, 4, 8), 32u);
  // A quarter of the remaining tasks' share per thread of all ranks: 400 / (4 · 20) = 5.
  EXPECT_EQ(dispatch_job_size(400, 1, 20), 5u);
  // The end of a run: the floor, 2 tasks per thread (a worker never asks for fewer than it needs
  // to stay busy for a round trip).
  EXPECT_EQ(dispatch_job_size(3, 1, 2), 2u);
  EXPECT_EQ(dispatch_job_size(0, 3, 6), 6u);
  // Never smaller as more remains; a rank with more threads than the job's total counts its own.
  std::size_t last = 0;
  for (std::uint64_t remaining = 0; remaining < 2000; remaining += 7) {
    const std::size_t size = dispatch_job_size(remaining, 2, 4);
    EXPECT_GE(size, last) << remaining;
    EXPECT_GE(size, 4u);
    EXPECT_LE(size, 16u);
    last = size;
  }
  EXPECT_EQ(dispatch_job_size(1000, 0, 0), 8u);  // 0 threads count as 1
}

TEST(DispatchJobSize, GivesEachThreadAtLeastTenMillisecondsOfWorkWhenTasksAreCheap) {
  // 1 ms tasks: at least 10 per thread, at most 40 per thread.
  EXPECT_EQ(dispatch_job_size(100000, 1, 2, 0.001), 40u);
  EXPECT_EQ(dispatch_job_size(100000, 2, 4, 0.001), 80u);
  EXPECT_EQ(dispatch_job_size(3, 1, 2, 0.001), 10u);
  EXPECT_EQ(dispatch_job_size(400, 1, 4, 0.001), 25u);  // the guided share: 400 / (4 · 4)
  // Tasks of 5 ms and more: the bounds of an unknown cost, 2..8 per thread.
  for (double seconds : {0.005, 0.03, 2.0}) {
    EXPECT_EQ(dispatch_job_size(100000, 1, 2, seconds), dispatch_job_size(100000, 1, 2)) << seconds;
    EXPECT_EQ(dispatch_job_size(3, 2, 4, seconds), dispatch_job_size(3, 2, 4)) << seconds;
  }
  // Near-free tasks (failed ones) are capped at 64 tasks per thread for the floor.
  EXPECT_EQ(dispatch_job_size(0, 1, 2, 1e-7), 64u);
  EXPECT_EQ(dispatch_job_size(100000, 1, 2, 1e-7), 256u);
}

TEST(QueueLowWater, KeepsTwoTasksAndTenMillisecondsOfWorkPerThreadQueued) {
  EXPECT_EQ(queue_low_water(1, 0.0), 2u);  // cost not known yet
  EXPECT_EQ(queue_low_water(3, 0.0), 6u);
  EXPECT_EQ(queue_low_water(1, 0.05), 2u);
  EXPECT_EQ(queue_low_water(1, 0.004), 3u);  // ⌈10 / 4⌉
  EXPECT_EQ(queue_low_water(2, 0.0006), 34u);
  EXPECT_EQ(queue_low_water(0, 0.0), 2u);  // 0 threads count as 1
}

TEST(BacklogShare, GivesTheAskingWorkerItsShareByThreadsRoundedDown) {
  EXPECT_EQ(backlog_share(3, 1, 1), 1u);
  EXPECT_EQ(backlog_share(4, 1, 1), 2u);
  EXPECT_EQ(backlog_share(1, 1, 1), 0u);  // the last queued task stays: the worker is stopped
  EXPECT_EQ(backlog_share(0, 4, 1), 0u);
  EXPECT_EQ(backlog_share(9, 1, 2), 3u);
  EXPECT_EQ(backlog_share(10, 4, 1), 8u);
  EXPECT_EQ(backlog_share(5, 0, 0), 2u);  // 0 threads count as 1
  for (std::size_t b = 0; b < 50; ++b) EXPECT_LE(backlog_share(b, 3, 2), b);
}

TEST(UpdateTaskSeconds, StartsAtTheFirstTaskAndFollowsAChangeOfCost) {
  EXPECT_DOUBLE_EQ(update_task_seconds(0.0, 0.004), 0.004);
  EXPECT_DOUBLE_EQ(update_task_seconds(0.004, 0.012), 0.005);  // 1/8 of the way
  double mean = 0.004;
  for (int i = 0; i < 60; ++i) mean = update_task_seconds(mean, 0.0005);
  EXPECT_NEAR(mean, 0.0005, 1e-5);  // 60 tasks of a cheaper pair: the mean is theirs
}

TEST(RunTasks, ReportsTheRunsCpuAndTheIdleSecondsOfItsThreadsPerRank) {
  const MpiSession session;  // a plain process: one rank
  if (LocalExecutor(2).threads() < 2) GTEST_SKIP() << "needs 2 threads";
  ShardPlan plan = make_shard_plan({0, 1, 2}, 3, 1);
  std::atomic<int> calls = 0;
  std::atomic<int> started = 0;
  const TaskFunction task = [&](std::uint64_t k) {
    ++calls;
    if (k < 2) {
      // Tasks 0 and 1 start together, so both threads are in the pool (a loaded machine may
      // start oneTBB's second worker late); then task 0 runs long and the other thread idles.
      ++started;
      for (int wait = 0; started.load() < 2 && wait < 10000; ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    spin_cpu(k == 0 ? 0.15 : 0.01);
    return TaskOutcome{k, true, "", "r", 0.0};
  };
  std::vector<std::uint64_t> committed;
  const CommitSink sink = [&](std::vector<TaskOutcome>&& batch) {
    for (const auto& o : batch) committed.push_back(o.task);
  };
  const RunSummary s = run_tasks(session, plan, 0, task, sink, {.threads = 2, .progress = {.quiet = true}});
  EXPECT_EQ(calls.load(), 3);
  EXPECT_EQ(committed.size(), 3u);
  ASSERT_EQ(s.cpu_seconds.size(), 1u);
  ASSERT_EQ(s.idle_seconds.size(), 1u);
  EXPECT_GE(s.cpu_seconds[0], 0.15);  // at least what the tasks burnt
  // The other thread ran the two short tasks and then waited for the long one to end.
  EXPECT_GE(s.idle_seconds[0], 0.08);
  EXPECT_LE(s.idle_seconds[0], 2.0 * s.wall_seconds);
}

}  // namespace
}  // namespace topomorph::scheduler
