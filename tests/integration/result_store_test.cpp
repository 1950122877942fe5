// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include "core/common/errors.h"
#include "storage/allpairs_store.h"
#include "storage/file_util.h"
#include "storage/native_graph.h"
#include "storage/store_check.h"
#include "storage/store_info.h"
#include "storage/store_reader.h"
#include "tests/support/store_fixtures.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::storage;
using topomorph::testing::TempDir;

AllPairsManifest manifest(std::size_t n = 4, std::uint64_t seed = 7) {
  return topomorph::testing::small_manifest(n, "baseline", seed);
}

PairRecord result(std::uint32_t i, std::uint32_t j) { return topomorph::testing::fixture_pair(i, j); }

std::vector<PairRecord> all_results(std::uint32_t n) { return topomorph::testing::fixture_pairs(n); }

TEST(PairIndex, RoundTripsEveryPair) {
  for (std::uint64_t n : {2u, 3u, 7u, 40u}) {
    std::uint64_t k = 0;
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = i + 1; j < n; ++j, ++k) {
        EXPECT_EQ(pair_index(i, j, n), k);
        EXPECT_EQ(pair_at(k, n), std::make_pair(i, j));
      }
    EXPECT_EQ(k, pair_count(n));
  }
}

TEST(ResultStore, CommitsConsolidatesAndReadsBack) {
  const TempDir tmp;
  const auto dir = tmp / "store";
  {
    auto store = AllPairsStore::open(dir, manifest(), false);
    auto all = all_results(4);
    store.commit_records({all.begin(), all.begin() + 2});
    store.commit_records({all.begin() + 2, all.end()});
    EXPECT_EQ(store.committed_count(), 6u);
    store.consolidate({1.5, 1, 2});
  }
  const auto info = read_store_info(dir);
  EXPECT_EQ(info.pair_total, 6u);
  EXPECT_EQ(info.pairs_committed, 6u);
  EXPECT_EQ(info.results_pairs, 6u);
  EXPECT_EQ(info.batches, 2u);
  EXPECT_EQ(info.pairs_failed, 1u);  // (1, 3)
  ASSERT_TRUE(info.timing);
  EXPECT_EQ(info.timing->threads_per_rank, 2u);

  const auto reader = StoreReader::open(dir);
  ASSERT_EQ(reader->shape_count(), 4u);
  EXPECT_TRUE(reader->has_results());
  EXPECT_EQ(reader->manifest().shapes[2].name, "shape2");
  EXPECT_DOUBLE_EQ(reader->distance(0, 2), result(0, 2).energy);
  EXPECT_DOUBLE_EQ(reader->distance(2, 0), result(0, 2).energy);
  EXPECT_DOUBLE_EQ(reader->directed_energy(0, 2), result(0, 2).energy_forward);
  EXPECT_DOUBLE_EQ(reader->directed_energy(2, 0), result(0, 2).energy_backward);
  EXPECT_TRUE(std::isnan(reader->distance(1, 3)));  // failed pair
  EXPECT_EQ(reader->distance_row(2)[2], 0.0);

  const auto pair = reader->pair(3, 2);
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->source, 2u);
  EXPECT_EQ(pair->target, 3u);
  EXPECT_EQ(pair->part_pairs.size(), 3u);
  EXPECT_EQ(pair->part_pairs[2].target_part, 3u);
  ASSERT_EQ(pair->unmatched.size(), 1u);
  EXPECT_EQ(pair->unmatched[0].part, 4u);
  EXPECT_EQ(*pair, result(2, 3));
  const auto failed = reader->pair(1, 3);
  ASSERT_TRUE(failed);
  EXPECT_FALSE(failed->ok);
  EXPECT_EQ(failed->error, "pair failed on purpose");

  const auto check = check_store(dir);
  EXPECT_TRUE(check.problems.empty()) << check.problems.front();
  EXPECT_EQ(check.pairs_checked, 6u);
}

TEST(ResultStore, ConsolidatedBytesDoNotDependOnBatchingOrTime) {
  const TempDir tmp;
  auto all = all_results(5);
  {
    auto a = AllPairsStore::open(tmp / "a", manifest(5), false);
    a.commit_records(all);
    a.consolidate({1.0, 1, 1});
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // object timestamps would differ now
  {
    auto b = AllPairsStore::open(tmp / "b", manifest(5), false);
    std::vector<PairRecord> reversed(all.rbegin(), all.rend());
    for (std::size_t k = 0; k < reversed.size(); k += 3)
      b.commit_records(
          {reversed.begin() + static_cast<long>(k), reversed.begin() + static_cast<long>(std::min(k + 3, reversed.size()))});
    b.consolidate({9.0, 4, 2});
  }
  EXPECT_EQ(read_file(tmp / "a" / "results.h5"), read_file(tmp / "b" / "results.h5"));
  EXPECT_NE(read_file(tmp / "a" / "timing.h5"), read_file(tmp / "b" / "timing.h5"));
}

TEST(ResultStore, MergeWindowDoesNotChangeBytesEvenAcrossChunks) {
  // 60 shapes: 1770 pairs and 5310 part pair rows, more than one 4096-row chunk.
  const TempDir tmp;
  auto all = all_results(60);
  auto store = AllPairsStore::open(tmp / "s", manifest(60), false);
  for (std::size_t k = 0; k < all.size(); k += 97)
    store.commit_records({all.begin() + static_cast<long>(k), all.begin() + static_cast<long>(std::min(k + 97, all.size()))});
  store.consolidate({});
  const std::string whole = read_file(tmp / "s" / "results.h5");
  for (std::size_t window : {1u, 7u, 500u}) {
    store.consolidate({}, window);
    EXPECT_EQ(read_file(tmp / "s" / "results.h5"), whole) << window;
  }
  const auto check = check_store(tmp / "s");
  EXPECT_TRUE(check.problems.empty()) << check.problems.front();
}

TEST(ResultStore, RefusesOtherRunsAndResumesItsOwn) {
  const TempDir tmp;
  const auto dir = tmp / "store";
  auto all = all_results(4);
  {
    auto store = AllPairsStore::open(dir, manifest(), false);
    store.commit_records({all.begin(), all.begin() + 3});
  }
  EXPECT_THROW((void)AllPairsStore::open(dir, manifest(), false), StoreError);
  try {
    (void)AllPairsStore::open(dir, manifest(5), true);
    FAIL() << "another collection was accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("another collection"), std::string::npos) << e.what();
  }
  try {
    (void)AllPairsStore::open(dir, manifest(4, 8), true);
    FAIL() << "another seed was accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("seed"), std::string::npos) << e.what();
  }
  auto resumed = AllPairsStore::open(dir, manifest(), true);
  EXPECT_EQ(resumed.committed_count(), 3u);
  EXPECT_TRUE(resumed.is_committed(pair_index(0, 1, 4)));
  EXPECT_FALSE(resumed.is_committed(pair_index(1, 2, 4)));
  EXPECT_THROW(resumed.commit_records({result(0, 1)}), InvalidInput);  // never twice
  // A non-store folder with files in it is never taken over.
  topomorph::testing::write_text(tmp / "other" / "notes.txt", "mine");
  EXPECT_THROW((void)AllPairsStore::open(tmp / "other", manifest(), false), StoreError);
}

TEST(ResultStore, TornJournalLineAndOrphanBatchAreIgnored) {
  const TempDir tmp;
  const auto dir = tmp / "store";
  auto all = all_results(4);
  {
    auto store = AllPairsStore::open(dir, manifest(), false);
    store.commit_records({all.begin(), all.begin() + 2});
  }
  // A crash mid-append leaves a partial line; a crash after the rename leaves an orphan file.
  { std::ofstream(dir / "journal.log", std::ios::app) << "commit 1 batch-00000001.h5 4 00"; }
  std::filesystem::copy_file(dir / "batches" / "batch-00000000.h5", dir / "batches" / "batch-00000001.h5");
  {
    auto store = AllPairsStore::open(dir, manifest(), true);
    EXPECT_EQ(store.committed_count(), 2u);
    store.commit_records({all.begin() + 2, all.end()});  // overwrites the orphan name
    store.consolidate({});
  }
  const auto check = check_store(dir);
  EXPECT_TRUE(check.problems.empty()) << check.problems.front();
  EXPECT_EQ(check.pairs_checked, 6u);
}

TEST(ResultStore, CheckFindsDamagedBatches) {
  const TempDir tmp;
  const auto dir = tmp / "store";
  {
    auto store = AllPairsStore::open(dir, manifest(), false);
    store.commit_records(all_results(4));
    store.consolidate({});
  }
  {
    std::fstream f(dir / "batches" / "batch-00000000.h5", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-16, std::ios::end);
    f.write("garbage!", 8);
  }
  const auto check = check_store(dir);
  ASSERT_FALSE(check.problems.empty());
  EXPECT_NE(check.problems.front().find("batch-00000000.h5"), std::string::npos);
  EXPECT_THROW((void)read_store_info(tmp / "nothing"), MissingInput);
}

TEST(ResultStore, UnwritableFolderIsAClearError) {
  const TempDir tmp;
  topomorph::testing::write_text(tmp / "file", "x");
  EXPECT_THROW((void)AllPairsStore::open(tmp / "file", manifest(), false), CannotCreate);
  EXPECT_THROW((void)AllPairsStore::open(tmp / "file" / "sub", manifest(), false), CannotCreate);
}

}  // namespace
}  // namespace topomorph
