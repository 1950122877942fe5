// SPDX-License-Identifier: GPL-3.0-or-later
// The scheduler with a deterministic stand-in pair function (the real matcher runs in
// tests/integration): plans, message codec, and byte-identical stores at any thread count and
// shard size, including after a resume.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <set>

#include "core/common/errors.h"
#include "core/common/pair_index.h"
#include "core/common/rng.h"
#include "scheduler/shard_plan.h"
#include "scheduler/task_dispatcher.h"
#include "storage/allpairs_store.h"
#include "storage/file_util.h"
#include "storage/store_check.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::scheduler;
using topomorph::testing::TempDir;

storage::PairRecord fake_pair(std::uint64_t k, std::uint32_t i, std::uint32_t j) {
  Rng rng(task_seed(42, k));
  storage::PairRecord r;
  r.source = i;
  r.target = j;
  r.ok = k % 7 != 3;
  if (!r.ok) {
    r.error = "fake failure of pair " + std::to_string(k);
    return r;
  }
  r.energy_forward = rng.uniform();
  r.energy_backward = rng.uniform();
  r.energy = std::min(r.energy_forward, r.energy_backward);
  r.reversed = r.energy_backward < r.energy_forward;
  r.deformation = rng.uniform();
  r.connectivity = rng.uniform();
  r.split = 0;
  for (std::uint32_t m = 0; m < 1 + k % 4; ++m) r.part_pairs.push_back({m, m, m, 0, 0, 0, storage::schema::kNoPiece});
  r.unmatched.push_back({0, 9});
  double spin = 0;
  for (int s = 0; s < 2000 * static_cast<int>(1 + (i * j) % 5); ++s) spin += std::sqrt(s + rng.uniform());
  r.deformation += spin * 0.0;  // uneven cost, deterministic value
  return r;
}

storage::AllPairsManifest manifest(std::size_t n) {
  storage::AllPairsManifest m;
  m.method = "fake";
  m.seed = 42;
  for (std::size_t i = 0; i < n; ++i)
    m.shapes.push_back({"s" + std::to_string(i), "/x/s" + std::to_string(i), "{}", static_cast<std::uint32_t>(10 + i % 4)});
  return m;
}

std::vector<std::uint32_t> parts(const storage::AllPairsManifest& m) {
  std::vector<std::uint32_t> p;
  for (const auto& s : m.shapes) p.push_back(s.part_count);
  return p;
}

RunSummary run(const std::filesystem::path& dir, std::size_t n, std::size_t threads, std::size_t shard, bool resume = false,
               std::uint64_t limit = 0, std::size_t commit = 5) {
  const MpiSession session;
  auto store = storage::AllPairsStore::open(dir, manifest(n), resume);
  const auto plan = make_all_pairs_plan(parts(store.manifest()), {.shard_size = shard, .limit_pairs = limit},
                                        [&](std::uint64_t k) { return store.is_committed(k); });
  DispatchOptions options{.threads = threads, .commit_tasks = commit, .progress = {.quiet = true}};
  const TaskFunction task = [n](std::uint64_t k) {
    const auto [i, j] = pair_at(k, n);
    const storage::PairRecord r = fake_pair(k, i, j);
    return TaskOutcome{k, r.ok, r.error, storage::encode_pair_record(r), 0.0};
  };
  const CommitSink sink = [&](std::vector<TaskOutcome>&& batch) {
    std::vector<storage::TaskRecord> records;
    for (auto& o : batch) records.push_back({o.task, std::move(o.record), o.seconds});
    store.commit(std::move(records));
  };
  RunSummary summary = run_tasks(session, plan, store.committed_count(), task, sink, options);
  if (!summary.interrupted) store.consolidate({});
  return summary;
}

TEST(ShardPlan, CoversEveryPairOnceMostExpensiveFirst) {
  const std::vector<std::uint32_t> part_counts{3, 10, 1, 7, 2};
  const auto plan = make_all_pairs_plan(part_counts, {.shard_size = 3});
  EXPECT_EQ(plan.task_total, 10u);
  EXPECT_EQ(plan.task_planned, 10u);
  EXPECT_EQ(plan.shards.size(), 4u);
  std::set<std::uint64_t> seen;
  std::uint64_t prev_cost = ~0ull;
  for (const auto& shard : plan.shards)
    for (std::uint64_t k : shard.tasks) {
      EXPECT_TRUE(seen.insert(k).second);
      const auto [i, j] = pair_at(k, 5);
      const std::uint64_t cost = std::uint64_t{part_counts[i]} * part_counts[j];
      EXPECT_LE(cost, prev_cost);
      prev_cost = cost;
    }
  EXPECT_EQ(plan.shards.front().tasks.front(), pair_index(1, 3, 5));  // 10 × 7 parts
  const auto rest =
      make_all_pairs_plan(part_counts, {.shard_size = 4, .limit_pairs = 6}, [](std::uint64_t k) { return k % 2 == 0; });
  EXPECT_EQ(rest.task_planned, 3u);
  EXPECT_THROW((void)make_all_pairs_plan(part_counts, {.shard_size = 0}), InvalidInput);
}

TEST(ShardPlan, CostOrderIsStableAndTakesEveryTask) {
  CostOrder order;
  for (std::uint64_t t = 0; t < 10; ++t) order.add(t, t % 3);
  EXPECT_EQ(order.take(), (std::vector<std::uint64_t>{2, 5, 8, 1, 4, 7, 0, 3, 6, 9}));
  EXPECT_TRUE(order.take().empty());
  const auto plan = make_shard_plan({7, 3, (std::uint64_t{1} << 40)}, std::uint64_t{1} << 41, 2);
  ASSERT_EQ(plan.shards.size(), 2u);
  EXPECT_EQ(plan.shards[1].tasks, (std::vector<std::uint64_t>{std::uint64_t{1} << 40}));  // ids beyond 32 bits
}

TEST(TaskOutcomeCodec, RoundTripsOutcomesAndRefusesTruncatedBytes) {
  const std::vector<TaskOutcome> in{{0, true, "", std::string("record\0bytes", 12), 0.5},
                                    {(std::uint64_t{1} << 35) + 3, false, "pair (0, 4) failed", "x", 1.25}};
  const auto out = decode_outcomes(encode_outcomes(in));
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].record, in[0].record);
  EXPECT_EQ(out[1].task, in[1].task);
  EXPECT_FALSE(out[1].ok);
  EXPECT_EQ(out[1].error, in[1].error);
  EXPECT_EQ(out[1].seconds, 1.25);
  const std::string bytes = encode_outcomes(in);
  for (std::size_t cut : {std::size_t{3}, std::size_t{20}, bytes.size() - 1})
    EXPECT_THROW((void)decode_outcomes(bytes.substr(0, cut)), FormatError) << cut;
  EXPECT_THROW((void)decode_outcomes(bytes + "!"), FormatError);
  // A message header before the outcomes: the same bytes after it.
  const std::string header("\x02\x00\x00\x00", 4);
  EXPECT_EQ(encode_outcomes(in, header), header + bytes);
  EXPECT_EQ(encode_outcomes({}, header), header + encode_outcomes({}));
}

TEST(AllPairs, StoresAreByteIdenticalAtAnyThreadCountAndShardSize) {
  const TempDir tmp;
  const std::size_t n = 9;
  const auto serial = run(tmp / "serial", n, 1, 1);
  EXPECT_EQ(serial.tasks_done, 36u);
  EXPECT_GT(serial.tasks_failed, 0u);
  EXPECT_EQ(serial.task_seconds.size(), 36u);
  const std::string expected = storage::read_file(tmp / "serial" / "results.h5");
  for (auto [threads, shard] : {std::pair<std::size_t, std::size_t>{2, 1}, {4, 3}, {2, 50}}) {
    const auto dir = tmp / ("t" + std::to_string(threads) + "s" + std::to_string(shard));
    const auto s = run(dir, n, threads, shard);
    EXPECT_EQ(s.tasks_done, 36u);
    // The threads that actually ran: oneTBB caps a request at its process-wide limit (the cores).
    const auto limit = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    EXPECT_EQ(s.threads_per_rank, std::min(threads, limit));
    EXPECT_EQ(storage::read_file(dir / "results.h5"), expected) << threads << " threads, shard " << shard;
  }
  const auto check = storage::check_store(tmp / "serial");
  EXPECT_TRUE(check.problems.empty()) << check.problems.front();
}

TEST(AllPairs, ResumeSkipsCommittedPairsAndEndsIdentical) {
  const TempDir tmp;
  const std::size_t n = 8;
  (void)run(tmp / "full", n, 2, 2);
  const auto first = run(tmp / "resumed", n, 2, 2, false, 11);
  EXPECT_EQ(first.tasks_done, 11u);
  const auto second = run(tmp / "resumed", n, 1, 5, true);
  EXPECT_EQ(second.tasks_before, 11u);
  EXPECT_EQ(second.tasks_done, 28u - 11u);
  EXPECT_EQ(storage::read_file(tmp / "resumed" / "results.h5"), storage::read_file(tmp / "full" / "results.h5"));
  const auto third = run(tmp / "resumed", n, 1, 5, true);
  EXPECT_EQ(third.tasks_done, 0u);
  EXPECT_EQ(third.tasks_planned, 0u);
}

}  // namespace
}  // namespace topomorph
