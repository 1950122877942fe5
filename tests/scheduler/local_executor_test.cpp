// SPDX-License-Identifier: GPL-3.0-or-later
#include "scheduler/local_executor.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>

#include "core/common/rng.h"
#include "tests/support/graph_builders.h"
#include "workers/ingest_task.h"

namespace topomorph {
namespace {

TEST(LocalExecutor, RecordsComeBackInTaskOrderAtEveryThreadCount) {
  std::vector<std::uint64_t> tasks(257);
  for (std::size_t i = 0; i < tasks.size(); ++i) tasks[i] = i;
  auto runner = [](const std::uint64_t& t) {
    Rng rng(task_seed(99, t));
    double acc = 0;
    for (int k = 0; k < 1000; ++k) acc += rng.uniform();
    return acc;
  };
  const auto serial = scheduler::LocalExecutor(1).map(tasks, runner);
  for (std::size_t threads : {2u, 4u}) EXPECT_EQ(scheduler::LocalExecutor(threads).map(tasks, runner), serial) << threads;
}

TEST(LocalExecutor, EveryIndexRunsExactlyOnce) {
  std::vector<std::atomic<int>> hits(1000);
  scheduler::LocalExecutor(4).for_each_index(hits.size(), [&](std::size_t i) { hits[i]++; });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  EXPECT_GE(scheduler::LocalExecutor().threads(), 1u);
}

TEST(LocalExecutor, ReportsTheThreadsThatActuallyRun) {
  // Issue 14: `--threads 100000` reported "× 100000 thread(s)" after oneTBB limited it.
  const auto limit = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  EXPECT_EQ(scheduler::LocalExecutor(100000).threads(), limit);
  EXPECT_EQ(scheduler::LocalExecutor(1).threads(), 1u);
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  EXPECT_EQ(scheduler::LocalExecutor(8).threads(), 1u);
  EXPECT_EQ(scheduler::LocalExecutor(0).threads(), 1u);
}

TEST(IngestTask, SummarizesValidGraphsAndReportsInvalidOnes) {
  const StructureGraph good = testing::simple_table();
  StructureGraph bad = good;
  bad.contacts[ContactId(0)].b = PartId(77);
  const std::vector<workers::IngestTask> tasks{{TaskId(0), &good}, {TaskId(1), &bad}, {TaskId(2), nullptr}};
  const auto records =
      scheduler::LocalExecutor(2).map(tasks, [](const workers::IngestTask& t) { return workers::run_ingest_task(t); });
  EXPECT_TRUE(records[0].ok);
  EXPECT_EQ(records[0].summary.parts.size(), 5u);
  EXPECT_FALSE(records[1].ok);
  EXPECT_FALSE(records[1].issues.empty());
  EXPECT_FALSE(records[2].ok);
  EXPECT_NE(records[2].error.find("task 2"), std::string::npos);
}

}  // namespace
}  // namespace topomorph
