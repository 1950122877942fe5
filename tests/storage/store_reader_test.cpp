// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of storage/store_reader.h (opened once, answers from results.h5 and from batches newer
// than it, sees a run still writing), and of damage that must never reach the HDF5 parser
// unnoticed: results.h5 with flipped bytes, an edited manifest.
#include "storage/store_reader.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/common/errors.h"
#include "core/common/pair_index.h"
#include "storage/allpairs_store.h"
#include "storage/file_util.h"
#include "storage/result_schema.h"
#include "storage/run_journal.h"
#include "storage/store_check.h"
#include "storage/store_info.h"
#include "tests/support/store_fixtures.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::storage;
using topomorph::testing::fixture_pair;
using topomorph::testing::fixture_pairs;
using topomorph::testing::TempDir;
namespace fs = std::filesystem;

AllPairsManifest manifest(std::size_t n) { return topomorph::testing::small_manifest(n, "baseline", 3); }

/// Every answer of the reader for pair (i, j) agrees with fixture_pair or says "not computed".
void expect_pair(const StoreReader& reader, std::uint32_t i, std::uint32_t j, bool computed) {
  const auto record = reader.pair(j, i);  // either order
  const double d = reader.distance(i, j);
  if (!computed) {
    EXPECT_FALSE(record) << i << "," << j;
    EXPECT_TRUE(std::isnan(d));
    return;
  }
  ASSERT_TRUE(record) << i << "," << j;
  const PairRecord want = fixture_pair(i, j);
  EXPECT_EQ(*record, want);
  if (want.ok) {
    EXPECT_EQ(d, want.energy);
    EXPECT_EQ(reader.distance(j, i), want.energy);
    EXPECT_EQ(reader.directed_energy(j, i), want.energy_backward);
  } else {
    EXPECT_TRUE(std::isnan(d));
  }
}

TEST(StoreReader, AnswersFromBatchesBeforeConsolidationAndFromResultsAfter) {
  const TempDir tmp;
  const fs::path dir = tmp / "s";
  const std::uint32_t n = 7;
  auto store = AllPairsStore::open(dir, manifest(n), false);
  const auto all = fixture_pairs(n);
  store.commit_records({all.begin(), all.begin() + 9});
  {
    const auto reader = StoreReader::open(dir);
    EXPECT_FALSE(reader->has_results());
    EXPECT_EQ(reader->pairs_committed(), 9u);
    for (std::uint64_t k = 0; k < all.size(); ++k) expect_pair(*reader, all[k].source, all[k].target, k < 9);
    EXPECT_THROW((void)reader->pair(0, n), NotFound);
    EXPECT_THROW((void)reader->shape_id("nope"), NotFound);
    EXPECT_EQ(reader->shape_id("shape3"), 3u);
  }
  // A partial results.h5 (9 of 21 pairs), then more batches after it.
  store.consolidate({});
  store.commit_records({all.begin() + 9, all.begin() + 15});
  const auto reader = StoreReader::open(dir);
  EXPECT_TRUE(reader->has_results());
  EXPECT_EQ(reader->results_pairs(), 9u);
  EXPECT_EQ(reader->overlay_batches(), 1u);
  EXPECT_EQ(reader->pairs_committed(), 15u);
  for (std::uint64_t k = 0; k < all.size(); ++k) expect_pair(*reader, all[k].source, all[k].target, k < 15);
  // The rest, consolidated: the reader takes the new results.h5 in and drops the overlay.
  store.commit_records({all.begin() + 15, all.end()});
  store.consolidate({});
  EXPECT_TRUE(reader->refresh());
  EXPECT_FALSE(reader->refresh());
  EXPECT_EQ(reader->results_pairs(), all.size());
  EXPECT_EQ(reader->overlay_batches(), 0u);
  for (const PairRecord& r : all) expect_pair(*reader, r.source, r.target, true);
  const auto row = reader->distance_row(2);
  ASSERT_EQ(row.size(), n);
  EXPECT_EQ(row[2], 0.0);
  EXPECT_EQ(reader->pairs_failed(),
            static_cast<std::uint64_t>(std::count_if(all.begin(), all.end(), [](const PairRecord& r) { return !r.ok; })));
}

/// row_pairs(i) is pair(i, j) for every computed j > i, in ascending j.
void expect_rows(const StoreReader& reader, std::uint32_t n) {
  for (std::uint32_t i = 0; i < n; ++i) {
    std::vector<PairRecord> want;
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (auto r = reader.pair(i, j)) want.push_back(std::move(*r));
    EXPECT_EQ(reader.row_pairs(i), want) << "row " << i;
  }
}

TEST(StoreReader, RowPairsEqualThePairLookupsFromResultsAndBatches) {
  const TempDir tmp;
  const fs::path dir = tmp / "rows";
  const std::uint32_t n = 9;
  auto store = AllPairsStore::open(dir, manifest(n), false);
  const auto all = fixture_pairs(n);
  // Batches only; then a partial results.h5 with newer batches over it (including pairs inside
  // rows results.h5 has begun); then everything consolidated.
  store.commit_records({all.begin(), all.begin() + 5});
  store.commit_records({all.begin() + 20, all.begin() + 23});
  expect_rows(*StoreReader::open(dir), n);
  store.consolidate({});
  store.commit_records({all.begin() + 5, all.begin() + 11});
  store.commit_records({all.begin() + 30, all.end()});
  {
    const auto reader = StoreReader::open(dir);
    EXPECT_EQ(reader->overlay_batches(), 2u);
    expect_rows(*reader, n);
    // Failed pairs keep their message from either source.
    bool failed_seen = false;
    for (std::uint32_t i = 0; i < n; ++i)
      for (const PairRecord& r : reader->row_pairs(i))
        if (!r.ok) {
          failed_seen = true;
          EXPECT_EQ(r.error, "pair failed on purpose");
        }
    EXPECT_TRUE(failed_seen);
    EXPECT_THROW((void)reader->row_pairs(n), NotFound);
  }
  store.commit_records({all.begin() + 11, all.begin() + 20});
  store.commit_records({all.begin() + 23, all.begin() + 30});
  store.consolidate({});
  const auto reader = StoreReader::open(dir);
  EXPECT_EQ(reader->overlay_batches(), 0u);
  expect_rows(*reader, n);
  EXPECT_TRUE(reader->row_pairs(n - 1).empty());
}

TEST(PairRecord, CorrespondencePairsLeaveOutEmptySidesAndRepeats) {
  PairRecord r = fixture_pair(0, 1);
  r.part_pairs.push_back(r.part_pairs.front());
  r.part_pairs.push_back(
      {3, schema::kNoPart, 2, static_cast<std::uint8_t>(schema::MatchKind::ToNothing), 0, 0, schema::kNoPiece});
  r.part_pairs.push_back(
      {4, 5, schema::kNoPart, static_cast<std::uint8_t>(schema::MatchKind::ToNothing), 0, 0, schema::kNoPiece});
  EXPECT_EQ(correspondence_pairs(r),
            (std::vector<PartPair>{{PartId(0), PartId(1)}, {PartId(1), PartId(2)}, {PartId(2), PartId(3)}}));
  EXPECT_TRUE(correspondence_pairs(fixture_pair(0, 4)).empty());  // failed
}

TEST(StoreReader, ARunStillWritingShowsWholeCommittedBatchesOnly) {
  const TempDir tmp;
  const fs::path dir = tmp / "live";
  const std::uint32_t n = 24;  // 276 pairs in batches of 12
  const auto all = fixture_pairs(n);
  auto store = AllPairsStore::open(dir, manifest(n), false);
  store.commit_records({all.begin(), all.begin() + 12});
  const auto reader = StoreReader::open(dir);
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::size_t k = 12; k < all.size(); k += 12) {
      store.commit_records({all.begin() + static_cast<std::ptrdiff_t>(k),
                            all.begin() + static_cast<std::ptrdiff_t>(std::min(k + 12, all.size()))});
      if (k == 144) store.consolidate({});  // a consolidation midway, as a resumed run does
    }
    done = true;
  });
  // Readers query while one thread refreshes: every state seen is a whole number of batches, and
  // every pair it shows is exactly the committed record.
  std::atomic<int> bad{0};
  std::vector<std::thread> queries;
  for (int q = 0; q < 4; ++q)
    queries.emplace_back([&, q] {
      while (!done) {
        const std::uint64_t visible = reader->pairs_committed();
        if (visible % 12 != 0) ++bad;
        for (std::uint64_t k = static_cast<std::uint64_t>(q); k < all.size(); k += 17) {
          const auto r = reader->pair(all[k].source, all[k].target);
          if (r && !(*r == all[k])) ++bad;
        }
      }
    });
  std::uint64_t last = 0;
  while (!done || last < all.size()) {
    reader->refresh();
    const std::uint64_t now = reader->pairs_committed();
    EXPECT_GE(now, last);
    last = now;
    if (done && now < all.size()) reader->refresh();
  }
  writer.join();
  for (auto& t : queries) t.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_EQ(reader->pairs_committed(), all.size());
  for (const PairRecord& r : all) expect_pair(*reader, r.source, r.target, true);
}

/// A store of 8 shapes, fully committed and consolidated.
fs::path complete_store(const TempDir& tmp, const std::string& name) {
  const fs::path dir = tmp / name;
  auto store = AllPairsStore::open(dir, manifest(8), false);
  const auto all = fixture_pairs(8);
  store.commit_records({all.begin(), all.begin() + 14});
  store.commit_records({all.begin() + 14, all.end()});
  store.consolidate({});
  return dir;
}

TEST(StoreDamage, FlippedBytesAnywhereInResultsAreFoundBeforeHdf5ParsesThemAndRebuilt) {
  const TempDir tmp;
  const fs::path dir = complete_store(tmp, "s");
  const fs::path results = dir / schema::kResultsFile;
  const std::string original = read_file(results);
  ASSERT_GT(original.size(), 4000u);
  for (std::size_t step = 0; step < 40; ++step) {
    const std::size_t offset = step * (original.size() - 4) / 39;
    std::string damaged = original;
    for (std::size_t k = 0; k < 4; ++k) damaged[offset + k] = static_cast<char>(~damaged[offset + k]);
    testing::write_text(results, damaged);
    const StoreCheck check = check_store(dir);
    ASSERT_FALSE(check.problems.empty()) << "offset " << offset;
    EXPECT_NE(check.problems.front().find("results.h5: differs from its journaled hash"), std::string::npos)
        << check.problems.front();
    // Readers serve the committed batches instead, with the same answers.
    const auto reader = StoreReader::open(dir);
    EXPECT_FALSE(reader->has_results());
    EXPECT_NE(reader->results_problem().find("journaled hash"), std::string::npos);
    EXPECT_EQ(reader->pairs_committed(), 28u);
    expect_pair(*reader, 1, 6, true);
  }
  // A resume rebuilds it byte for byte (consolidation is deterministic).
  auto store = AllPairsStore::open(dir, manifest(8), true);
  store.consolidate({});
  EXPECT_EQ(read_file(results), original);
  EXPECT_TRUE(check_store(dir).problems.empty());
}

TEST(StoreDamage, AnEditedManifestIsNoticed) {
  const TempDir tmp;
  const fs::path dir = complete_store(tmp, "s");
  const auto path = dir / schema::kManifestFile;
  const std::string original = read_file(path);
  for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"method", "geotopo"}, {"seed", 4}, {"parameters", nlohmann::json::array({"method=geotopo"})}}) {
    auto j = nlohmann::json::parse(original);
    j[key] = value;
    testing::write_text(path, j.dump(1));
    EXPECT_THROW((void)check_store(dir), StoreError) << key;
    EXPECT_THROW((void)read_store_info(dir), StoreError) << key;
    EXPECT_THROW((void)StoreReader::open(dir), StoreError) << key;
  }
}

TEST(StoreDamage, InfoCountsVerifiedBatchesOnlyAndNamesTheDamaged) {
  const TempDir tmp;
  const fs::path dir = complete_store(tmp, "s");
  fs::remove(dir / schema::kResultsFile);
  fs::remove(dir / schema::kBatchDir / "batch-00000001.h5");
  const StoreInfo info = read_store_info(dir);
  EXPECT_EQ(info.pairs_committed, 14u);
  EXPECT_EQ(info.batches, 1u);
  ASSERT_EQ(info.lost_batches.size(), 1u);
  EXPECT_NE(info.lost_batches[0].find("batch-00000001.h5"), std::string::npos);
  // A duplicated journal line is a problem, never 200 % complete.
  const std::string journal = read_file(dir / schema::kJournalFile);
  testing::write_text(dir / schema::kJournalFile, journal + journal.substr(0, journal.find('\n') + 1));
  const StoreCheck check = check_store(dir);
  ASSERT_FALSE(check.problems.empty());
}

TEST(StoreDamage, ADuplicatedJournalLineNeverCountsPairsTwice) {
  // Issue 14: `store info` reported "125 of 105 pairs (119.0%)" after a journal line was duplicated.
  const TempDir tmp;
  const fs::path dir = complete_store(tmp, "s");
  const std::string journal = read_file(dir / schema::kJournalFile);
  testing::write_text(dir / schema::kJournalFile, journal + journal.substr(0, journal.find('\n') + 1));
  const StoreInfo info = read_store_info(dir);
  EXPECT_EQ(info.pairs_committed, 28u);
  EXPECT_EQ(info.pair_total, 28u);
  EXPECT_EQ(info.batches, 2u);
  EXPECT_EQ(StoreReader::open(dir)->pairs_committed(), 28u);
  // Without results.h5 the two batches alone, still once each.
  fs::remove(dir / schema::kResultsFile);
  EXPECT_EQ(read_store_info(dir).pairs_committed, 28u);
  EXPECT_FALSE(check_store(dir).problems.empty());  // and the check names the duplicate
}

TEST(StoreDamage, JournalLinesNameOnePlainFileOfTheRunFolder) {
  // parse_journal is what the fuzz target drives; a line naming "..", "." or a path is damage.
  const std::string ok = "commit 1 batch-00000001.h5 14 0123456789abcdef\npublish results.h5 4096 fedcba9876543210\ncommit 2 b";
  const Journal j = parse_journal(ok, "j");
  ASSERT_EQ(j.entries.size(), 2u);
  EXPECT_EQ(j.whole_bytes, ok.rfind('\n') + 1);  // the torn last line is not counted
  EXPECT_EQ(last_publish(j, "results.h5")->count, 4096u);
  for (const char* bad :
       {"commit 1 .. 14 0123456789abcdef\n", "commit 1 . 14 0123456789abcdef\n", "publish ../results.h5 1 0123456789abcdef\n",
        "commit 1 b 14 0123\n", "commit x b 1 0123456789abcdef\n"})
    EXPECT_THROW((void)parse_journal(bad, "j"), StoreError) << bad;
}

}  // namespace
}  // namespace topomorph
