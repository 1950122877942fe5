// SPDX-License-Identifier: GPL-3.0-or-later
// The scheduler with a deterministic stand-in pair function (the real matcher runs in
// tests/integration): plans, message codec, and byte-identical stores at any thread count and
// shard size, including after a resume.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/common/errors.h"
#include "core/common/rng.h"
#include "scheduler/mpi_dispatcher.h"
#include "scheduler/pair_codec.h"
#include "scheduler/shard_plan.h"
#include "storage/file_util.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::scheduler;
using topomorph::testing::TempDir;

storage::PairResult fake_pair(std::uint64_t k, std::uint32_t i, std::uint32_t j) {
  Rng rng(task_seed(42, k));
  storage::PairResult r;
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
  for (std::uint32_t m = 0; m < 1 + k % 4; ++m) r.part_pairs.push_back({m, m, m, 0});
  r.unmatched.push_back({0, 9});
  double spin = 0;
  for (int s = 0; s < 2000 * static_cast<int>(1 + (i * j) % 5); ++s) spin += std::sqrt(s + rng.uniform());
  r.deformation += spin * 0.0;  // uneven cost, deterministic value
  return r;
}

storage::RunManifest manifest(std::size_t n) {
  storage::RunManifest m;
  m.method = "fake";
  m.seed = 42;
  for (std::size_t i = 0; i < n; ++i)
    m.shapes.push_back({"s" + std::to_string(i), "/x/s" + std::to_string(i), "{}", static_cast<std::uint32_t>(10 + i % 4)});
  return m;
}

std::vector<std::uint32_t> parts(const storage::RunManifest& m) {
  std::vector<std::uint32_t> p;
  for (const auto& s : m.shapes) p.push_back(s.part_count);
  return p;
}

RunSummary run(const std::filesystem::path& dir, std::size_t n, std::size_t threads, std::size_t shard, bool resume = false,
               std::uint64_t limit = 0, std::size_t commit = 5) {
  const MpiSession session;
  auto store = storage::ResultStore::open(dir, manifest(n), resume);
  const auto plan = make_shard_plan(parts(store.manifest()), {.shard_size = shard, .limit_pairs = limit},
                                    [&](std::uint64_t k) { return store.is_committed(k); });
  DispatchOptions options{.threads = threads, .commit_pairs = commit, .progress = {.quiet = true}};
  return run_all_pairs(session, &store, plan, n, fake_pair, options);
}

TEST(ShardPlan, CoversEveryPairOnceMostExpensiveFirst) {
  const std::vector<std::uint32_t> part_counts{3, 10, 1, 7, 2};
  const auto plan = make_shard_plan(part_counts, {.shard_size = 3});
  EXPECT_EQ(plan.pair_total, 10u);
  EXPECT_EQ(plan.pair_planned, 10u);
  EXPECT_EQ(plan.shards.size(), 4u);
  std::set<std::uint64_t> seen;
  std::uint64_t prev_cost = ~0ull;
  for (const auto& shard : plan.shards)
    for (std::uint64_t k : shard.pairs) {
      EXPECT_TRUE(seen.insert(k).second);
      const auto [i, j] = storage::pair_at(k, 5);
      const std::uint64_t cost = std::uint64_t{part_counts[i]} * part_counts[j];
      EXPECT_LE(cost, prev_cost);
      prev_cost = cost;
    }
  EXPECT_EQ(plan.shards.front().pairs.front(), storage::pair_index(1, 3, 5));  // 10 × 7 parts
  const auto rest = make_shard_plan(part_counts, {.shard_size = 4, .limit_pairs = 6}, [](std::uint64_t k) { return k % 2 == 0; });
  EXPECT_EQ(rest.pair_planned, 3u);
  EXPECT_THROW((void)make_shard_plan(part_counts, {.shard_size = 0}), InvalidInput);
}

TEST(PairCodec, RoundTripsResults) {
  std::vector<storage::PairResult> in{fake_pair(0, 0, 1), fake_pair(3, 0, 4), fake_pair(5, 1, 2)};
  const auto out = decode_results(encode_results(in));
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].error, in[1].error);
  EXPECT_EQ(out[2].part_pairs.size(), in[2].part_pairs.size());
  EXPECT_EQ(out[2].energy, in[2].energy);
  EXPECT_EQ(out[0].unmatched[0].part, 9u);
  EXPECT_THROW((void)decode_results(encode_results(in).substr(0, 40)), InvalidInput);
}

TEST(AllPairs, StoresAreByteIdenticalAtAnyThreadCountAndShardSize) {
  const TempDir tmp;
  const std::size_t n = 9;
  const auto serial = run(tmp / "serial", n, 1, 1);
  EXPECT_EQ(serial.pairs_done, 36u);
  EXPECT_GT(serial.pairs_failed, 0u);
  EXPECT_EQ(serial.pair_seconds.size(), 36u);
  const std::string expected = storage::read_file(tmp / "serial" / "results.h5");
  for (auto [threads, shard] : {std::pair<std::size_t, std::size_t>{2, 1}, {4, 3}, {2, 50}}) {
    const auto dir = tmp / ("t" + std::to_string(threads) + "s" + std::to_string(shard));
    const auto s = run(dir, n, threads, shard);
    EXPECT_EQ(s.pairs_done, 36u);
    EXPECT_EQ(s.threads_per_rank, threads);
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
  EXPECT_EQ(first.pairs_done, 11u);
  const auto second = run(tmp / "resumed", n, 1, 5, true);
  EXPECT_EQ(second.pairs_before, 11u);
  EXPECT_EQ(second.pairs_done, 28u - 11u);
  EXPECT_EQ(storage::read_file(tmp / "resumed" / "results.h5"), storage::read_file(tmp / "full" / "results.h5"));
  const auto third = run(tmp / "resumed", n, 1, 5, true);
  EXPECT_EQ(third.pairs_done, 0u);
  EXPECT_EQ(third.pairs_planned, 0u);
}

}  // namespace
}  // namespace topomorph
