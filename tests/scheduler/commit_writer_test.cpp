// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of scheduler/commit_writer.h: rank 0's writer thread runs the sink batch after batch in
// submission order, off the calling thread, and hands the sink's error back.
#include "scheduler/commit_writer.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

#include "core/common/errors.h"

namespace topomorph::scheduler {
namespace {

std::vector<TaskOutcome> batch(std::uint64_t first, std::size_t count) {
  std::vector<TaskOutcome> b;
  for (std::size_t k = 0; k < count; ++k) b.push_back({first + k, true, "", "r" + std::to_string(first + k), 0.0});
  return b;
}

TEST(CommitWriter, RunsTheSinkOffTheCallerInSubmissionOrder) {
  std::vector<std::uint64_t> seen;
  std::thread::id sink_thread;
  const CommitSink sink = [&](std::vector<TaskOutcome>&& b) {
    sink_thread = std::this_thread::get_id();
    for (const auto& o : b) seen.push_back(o.task);
  };
  CommitWriter writer(sink);
  writer.submit(batch(0, 3));
  writer.submit(batch(10, 2));
  writer.submit(batch(3, 1));
  writer.drain();
  EXPECT_EQ(seen, (std::vector<std::uint64_t>{0, 1, 2, 10, 11, 3}));
  EXPECT_NE(sink_thread, std::this_thread::get_id());
  EXPECT_EQ(writer.committed_tasks(), 6u);
  EXPECT_EQ(writer.queued_tasks(), 0u);
  EXPECT_GE(writer.sink_seconds(), 0.0);
  EXPECT_THROW(writer.submit({}), InvalidInput);  // an empty batch is a bug
}

TEST(CommitWriter, TheSinksErrorReachesTheCallerAndLaterBatchesAreNotCommitted) {
  std::size_t calls = 0;
  const CommitSink sink = [&](std::vector<TaskOutcome>&& b) {
    ++calls;
    if (b.front().task == 5) throw IoError("disk full");
  };
  CommitWriter writer(sink);
  writer.submit(batch(0, 5));
  writer.submit(batch(5, 5));
  EXPECT_THROW(writer.drain(), IoError);
  EXPECT_EQ(writer.committed_tasks(), 5u);
  EXPECT_THROW(writer.check(), IoError);
  EXPECT_THROW(writer.submit(batch(10, 1)), IoError);
  EXPECT_EQ(calls, 2u);
}

}  // namespace
}  // namespace topomorph::scheduler
