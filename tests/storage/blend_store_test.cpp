// SPDX-License-Identifier: GPL-3.0-or-later
// The blend run store: record bytes, consolidation into blends.h5, the reader, kill-safe resume.
#include "storage/blend_store.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/blend/sample_blend_paths.h"
#include "core/common/errors.h"
#include "storage/blend_graph_codec.h"
#include "storage/blend_provenance.h"
#include "storage/blend_reader.h"
#include "storage/durable_file.h"
#include "storage/native_graph.h"
#include "storage/result_schema.h"
#include "tests/support/graph_builders.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

/// A chair blended into a table: seat → top, legs → legs, the back and its posts shrink.
struct Fixture {
  StructureGraph source = testing::simple_chair();
  StructureGraph target = testing::simple_table();
  Correspondence correspondence;
  std::shared_ptr<const BlendPlan> plan;
  BlendOptions options{.paths = 5, .inbetweens = 6, .distinct = 2};
  Fixture() {
    correspondence = testing::chair_to_table_correspondence(source, target);
    plan = prepare_blend(source, target, correspondence);
    options.describe = true;
  }
  [[nodiscard]] storage::BlendRecord record(std::size_t path) const {
    return storage::make_blend_record(0, blend_path(*plan, path, path_seed(9, path), options));
  }
  [[nodiscard]] storage::BlendPairManifest pair_manifest(storage::BlendManifest& m, const StructureGraph& a,
                                                         const StructureGraph& b) const {
    storage::BlendPairManifest p;
    p.source = m.add_shape(a.name, "", storage::format_native_graph(a));
    p.target = m.add_shape(b.name, "", storage::format_native_graph(b));
    p.correspondence_origin = "test";
    p.correspondence_json = storage::format_blend_correspondence(correspondence, source, target);
    for (const AugmentedNode& n : plan->graph().nodes) p.nodes.push_back(n.name);
    for (const BlendOp& op : plan->ops()) {
      storage::BlendManifestOp mo{to_string(op.kind), {}};
      for (BlendNodeId n : op.nodes) mo.nodes.push_back(n.value);
      p.ops.push_back(mo);
    }
    return p;
  }
  /// The run of the chair → table pair, and with `pairs` = 2 a second pair (the same plan under
  /// other shape names, so its records are valid).
  [[nodiscard]] storage::BlendManifest manifest(std::uint64_t seed = 9, std::size_t pairs = 1) const {
    storage::BlendManifest m;
    m.seed = seed;
    m.paths = static_cast<std::uint32_t>(options.paths);
    m.inbetweens = static_cast<std::uint32_t>(options.inbetweens);
    m.distinct = static_cast<std::uint32_t>(options.distinct);
    m.parameters = "blend.filter=1\n";
    m.pairs.push_back(pair_manifest(m, source, target));
    if (pairs == 2) {
      StructureGraph a = source, b = target;
      a.name = "chair_b";
      b.name = "table_b";
      m.pairs.push_back(pair_manifest(m, a, b));
    }
    return m;
  }
  [[nodiscard]] std::vector<storage::TaskRecord> tasks(std::initializer_list<std::size_t> paths, std::uint32_t pair = 0) const {
    std::vector<storage::TaskRecord> out;
    for (std::size_t p : paths) {
      storage::BlendRecord r = record(p);
      r.pair = pair;
      out.push_back({pair * options.paths + p, storage::encode_blend_record(r), 0.001 * static_cast<double>(p)});
    }
    return out;
  }
};

/// Ranking (score, then kept, then index) and two distinct in-betweens: the first and last kept ones.
storage::BlendSelection selection_of(std::uint32_t, const std::vector<storage::BlendRecord>& records) {
  storage::BlendSelection s;
  std::vector<BlendPath> paths;
  for (const auto& r : records) {
    BlendPath p;
    p.index = r.path;
    p.kept = r.kept;
    p.score = r.score;
    paths.push_back(p);
  }
  for (std::size_t i : rank_paths(paths)) s.ranking.push_back(static_cast<std::uint32_t>(i));
  for (const auto& r : records)
    if (!r.inbetweens.empty()) {
      if (s.distinct.empty())
        s.distinct.emplace_back(r.path, r.inbetweens.front().index);
      else if (s.distinct.size() == 1 && r.path != s.distinct[0].first)
        s.distinct.emplace_back(r.path, r.inbetweens.back().index);
    }
  return s;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(BlendRecord, RoundTripsThroughItsBytesAndRejectsDamagedOnes) {
  const Fixture f;
  const storage::BlendRecord r = f.record(3);
  ASSERT_TRUE(r.ok);
  ASSERT_FALSE(r.inbetweens.empty());
  EXPECT_EQ(r.inbetweens[0].local_t.size(), f.plan->graph().nodes.size());
  EXPECT_TRUE(r.inbetweens[0].descriptor.has_value());
  const std::string bytes = storage::encode_blend_record(r);
  EXPECT_EQ(storage::decode_blend_record(bytes), r);
  EXPECT_EQ(storage::encode_blend_record(storage::decode_blend_record(bytes)), bytes);
  EXPECT_THROW((void)storage::decode_blend_record(bytes.substr(0, bytes.size() - 3)), FormatError);
  EXPECT_THROW((void)storage::decode_blend_record(bytes + "x"), FormatError);
  std::string other = bytes;
  other[0] = 9;
  EXPECT_THROW((void)storage::decode_blend_record(other), FormatError);
  const storage::BlendRecord failed = storage::failed_blend_record(0, 4, 77, "path 4: boom");
  EXPECT_EQ(storage::decode_blend_record(storage::encode_blend_record(failed)), failed);
}

TEST(BlendStore, ConsolidatesAndTheReaderListsPathsAndInBetweens) {
  const Fixture f;
  const TempDir tmp;
  const fs::path dir = tmp / "run";
  {
    storage::BlendStore store = storage::BlendStore::open(dir, f.manifest(), false);
    store.commit(f.tasks({3, 1}));
    store.commit(f.tasks({0, 4, 2}));
    EXPECT_EQ(store.committed_count(), 5u);
    store.consolidate(selection_of);
  }
  const storage::BlendReader reader = storage::BlendReader::open(dir);
  EXPECT_NO_THROW(reader.check_pair("simple_chair", "simple_table"));
  EXPECT_THROW(reader.check_pair("simple_table", "simple_chair"), NotFound);
  EXPECT_TRUE(reader.complete());
  ASSERT_EQ(reader.paths().size(), 5u);
  EXPECT_EQ(reader.node_names().size(), f.plan->graph().nodes.size());
  for (std::size_t p = 0; p < 5; ++p) {
    const storage::BlendRecord r = f.record(p);
    const storage::BlendPathInfo& info = reader.paths()[p];
    EXPECT_EQ(info.seed, path_seed(9, p));
    EXPECT_EQ(info.score, r.score);
    EXPECT_EQ(info.kept, r.kept);
    EXPECT_EQ(info.order, r.order);
    EXPECT_EQ(reader.ranking()[info.rank], p);
    const auto ibs = reader.inbetweens(static_cast<std::uint32_t>(p));
    ASSERT_EQ(ibs.size(), r.inbetweens.size());
    for (std::size_t i = 0; i < ibs.size(); ++i) {
      EXPECT_EQ(ibs[i].index, r.inbetweens[i].index);
      EXPECT_EQ(ibs[i].t, r.inbetweens[i].t);
      EXPECT_EQ(ibs[i].local_t, r.inbetweens[i].local_t);
      EXPECT_EQ(ibs[i].scores.contact, r.inbetweens[i].scores.contact);
      EXPECT_EQ(ibs[i].scores.is_plausible(), r.inbetweens[i].scores.is_plausible());
      const StructureGraph g = reader.read_inbetween(static_cast<std::uint32_t>(p), ibs[i].index);
      EXPECT_EQ(storage::format_native_graph(g), storage::blend_graph_json(r.inbetweens[i].graph, "in-between"));
    }
  }
  EXPECT_EQ(reader.distinct().size(), 2u);
  EXPECT_EQ(storage::format_native_graph(reader.read_source()), storage::format_native_graph(f.source));
  // Unknown paths and indices are NotFound naming them.
  try {
    (void)reader.read_inbetween(0, 999);
    ADD_FAILURE() << "no error";
  } catch (const NotFound& e) {
    EXPECT_NE(std::string(e.what()).find("no in-between 999"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)reader.inbetweens(5), NotFound);
}

TEST(BlendStore, AKilledRunResumesToIdenticalBytes) {
  const Fixture f;
  const TempDir tmp;
  {
    storage::BlendStore clean = storage::BlendStore::open(tmp / "clean", f.manifest(), false);
    clean.commit(f.tasks({0, 1, 2, 3, 4}));
    clean.consolidate(selection_of);
  }
  const fs::path dir = tmp / "killed";
  {
    storage::BlendStore store = storage::BlendStore::open(dir, f.manifest(), false);
    store.commit(f.tasks({4}));
    store.commit(f.tasks({1}));
  }
  // kill -9 while committing a third batch: its file half-written under a temporary name and a torn
  // journal line.
  storage::append_durably(dir / storage::schema::kJournalFile, "commit 2 batch-0000");
  testing::write_text(storage::temporary_path(dir / storage::schema::kBatchDir / "batch-00000002.h5"), "partial");
  EXPECT_THROW((void)storage::BlendStore::open(dir, f.manifest(), false), StoreError);  // needs --resume
  try {
    (void)storage::BlendStore::open(dir, f.manifest(10), true);
    ADD_FAILURE() << "another seed was accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("seed 9"), std::string::npos) << e.what();
  }
  {
    storage::BlendStore store = storage::BlendStore::open(dir, f.manifest(), true);
    EXPECT_EQ(store.committed_count(), 2u);
    EXPECT_TRUE(store.is_committed(4));
    EXPECT_FALSE(store.is_committed(0));
    store.commit(f.tasks({2, 0}));
    store.commit(f.tasks({3}));
    store.consolidate(selection_of);
  }
  EXPECT_EQ(bytes_of(dir / storage::schema::kBlendsFile), bytes_of(tmp / "clean" / storage::schema::kBlendsFile));
  EXPECT_NO_THROW((void)storage::BlendReader::open(dir));
  // A damaged blends.h5 is refused by the reader.
  {
    std::fstream out(dir / storage::schema::kBlendsFile, std::ios::in | std::ios::out | std::ios::binary);
    out.seekp(600);
    out.put('\x5a');
  }
  EXPECT_THROW((void)storage::BlendReader::open(dir), StoreError);
}

TEST(BlendStore, ConsolidationOnThreadsWritesTheSameBytes) {
  const Fixture f;
  const TempDir tmp;
  // Graph texts of ~100 KB (each in-between's parts repeated under new names), so the in-between
  // graphs span many 256 KiB chunks and the chunk cache's evictions; two pairs, so selections run
  // side by side.
  std::size_t text_bytes = 0;
  const auto big = [&f, &text_bytes](std::initializer_list<std::size_t> paths, std::uint32_t pair) {
    std::vector<storage::TaskRecord> out;
    for (std::size_t p : paths) {
      storage::BlendRecord r = f.record(p);
      r.pair = pair;
      for (auto& b : r.inbetweens) {
        StructureGraph g = storage::decode_blend_graph(b.graph, "in-between");
        const std::size_t parts = g.parts.size();
        for (std::size_t k = 0; storage::format_native_graph(g).size() < 100000; ++k) {
          Part copy = g.parts.raw()[k % parts];
          copy.name += "_" + std::to_string(k * p);
          g.parts.push_back(std::move(copy));
        }
        b.graph = storage::encode_blend_graph(g);
        text_bytes += storage::format_native_graph(g).size();
      }
      out.push_back({pair * f.options.paths + p, storage::encode_blend_record(r), 0.0});
    }
    return out;
  };
  std::atomic<int> concurrent{0}, most{0};
  const auto select = [&](std::uint32_t q, const std::vector<storage::BlendRecord>& records) {
    most = std::max(most.load(), ++concurrent);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (const auto& r : records)
      for (const auto& b : r.inbetweens) EXPECT_TRUE(b.graph.empty() || !b.descriptor);  // graphs left out
    --concurrent;
    return selection_of(q, records);
  };
  const storage::ParallelFor on_threads = [](std::size_t count, const std::function<void(std::size_t)>& body) {
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < count; ++i) threads.emplace_back([&body, i] { body(i); });
    for (auto& t : threads) t.join();
  };
  std::vector<std::string> files;
  for (const bool parallel : {false, true}) {
    const fs::path dir = tmp / (parallel ? "threads" : "serial");
    storage::BlendStore store = storage::BlendStore::open(dir, f.manifest(9, 2), false);
    store.commit(big({3, 1, 0}, 1));
    store.commit(big({0, 4, 2, 1, 3}, 0));
    store.commit(big({4, 2}, 1));
    store.consolidate(select, parallel ? on_threads : storage::ParallelFor{});
    files.push_back(bytes_of(dir / storage::schema::kBlendsFile));
    EXPECT_TRUE(storage::BlendReader::open(dir, "chair_b", "table_b").complete());
  }
  EXPECT_GT(text_bytes / 2, std::size_t{5} * (std::size_t{256} << 10));  // more chunks than the chunk cache holds
  EXPECT_EQ(files[1], files[0]);
  EXPECT_EQ(most.load(), 2);  // the two pairs' selections ran at the same time
}

TEST(BlendStore, HoldsManyPairsAndTheReaderIsAViewOfOne) {
  const Fixture f;
  const TempDir tmp;
  const fs::path dir = tmp / "run";
  {
    storage::BlendStore store = storage::BlendStore::open(dir, f.manifest(9, 2), false);
    EXPECT_EQ(store.task_total(), 10u);
    store.commit(f.tasks({1, 3}, 1));
    store.commit(f.tasks({0, 1, 2, 3, 4}, 0));
    store.consolidate(selection_of);
  }
  // The first pair is complete, the second has paths 1 and 3.
  const auto pairs = storage::list_blend_pairs(dir);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].source, "simple_chair");
  EXPECT_EQ(pairs[1].target, "table_b");
  EXPECT_EQ(pairs[0].committed, 5u);
  EXPECT_EQ(pairs[1].committed, 2u);
  EXPECT_EQ(pairs[1].paths, 5u);
  try {
    (void)storage::BlendReader::open(dir);
    ADD_FAILURE() << "a run of two pairs opened without naming one";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("2 pairs"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("chair_b table_b"), std::string::npos) << e.what();
  }
  try {
    (void)storage::BlendReader::open(dir, "table_b", "chair_b");
    ADD_FAILURE() << "an unknown pair opened";
  } catch (const NotFound& e) {
    EXPECT_NE(std::string(e.what()).find("no pair table_b -> chair_b"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("reverse pair"), std::string::npos) << e.what();
  }
  const storage::BlendReader second = storage::BlendReader::open(dir, "chair_b", "table_b");
  EXPECT_EQ(second.pair_index(), 1u);
  EXPECT_EQ(second.pair_count(), 2u);
  EXPECT_FALSE(second.complete());
  ASSERT_EQ(second.paths().size(), 5u);
  EXPECT_FALSE(second.paths()[0].ok);
  EXPECT_TRUE(second.paths()[1].ok);
  EXPECT_EQ(second.ranking().size(), 2u);
  const storage::BlendRecord r3 = f.record(3);
  EXPECT_EQ(second.paths()[3].order, r3.order);
  const auto ibs = second.inbetweens(3);
  ASSERT_EQ(ibs.size(), r3.inbetweens.size());
  ASSERT_FALSE(ibs.empty());
  EXPECT_EQ(ibs.back().local_t, r3.inbetweens.back().local_t);
  EXPECT_EQ(storage::format_native_graph(second.read_inbetween(3, ibs.back().index)),
            storage::blend_graph_json(r3.inbetweens.back().graph, "in-between"));
  EXPECT_EQ(second.read_source().name, "chair_b");
  EXPECT_THROW((void)second.inbetweens(0).at(0), std::out_of_range);  // not committed: no rows
  const storage::BlendReader first = storage::BlendReader::open(dir, "simple_chair", "simple_table");
  EXPECT_EQ(first.distinct().size(), 2u);
  EXPECT_EQ(second.distinct().size(), 2u);
  EXPECT_EQ(storage::format_native_graph(first.read_target()), storage::format_native_graph(f.target));
}

TEST(BlendCorrespondence, RoundTripsByNamesAndNamesUnknownParts) {
  const Fixture f;
  Correspondence c = f.correspondence;
  c.matches.push_back({{f.source.part_id("back")}, {f.target.part_id("leg_a"), f.target.part_id("leg_b")}});
  c.matches.back().split = SplitForm::Cut;
  c.matches.back().pieces = {1, 0};
  const std::string text = storage::format_blend_correspondence(c, f.source, f.target);
  const Correspondence back = storage::parse_blend_correspondence(text, f.source, f.target, "test");
  ASSERT_EQ(back.matches.size(), c.matches.size());
  for (std::size_t m = 0; m < c.matches.size(); ++m) {
    EXPECT_EQ(back.matches[m].source, c.matches[m].source);
    EXPECT_EQ(back.matches[m].target, c.matches[m].target);
    EXPECT_EQ(back.matches[m].split, c.matches[m].split);
    EXPECT_EQ(back.matches[m].pieces, c.matches[m].pieces);
  }
  EXPECT_EQ(storage::format_blend_correspondence(back, f.source, f.target), text);
  try {
    (void)storage::parse_blend_correspondence(text, f.target, f.source, "run x");
    ADD_FAILURE() << "swapped shapes accepted";
  } catch (const NotFound& e) {
    EXPECT_NE(std::string(e.what()).find("run x: shape simple_table has no part"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)storage::parse_blend_correspondence("{\"matches\": 3", f.source, f.target, "x"), FormatError);
}

TEST(BlendProvenance, RoundTripsAndNamesBadMembers) {
  const TempDir tmp;
  storage::BlendProvenance p;
  p.source = "/data/a.xml";
  p.target = "/data/b.json";
  p.correspondence = "/data/correspondence.txt";
  p.t = 0.25;
  p.parts = {"back", "seat"};
  p.graph = tmp / "mid.json";
  storage::write_blend_provenance(p);
  EXPECT_TRUE(fs::exists(tmp / "mid.json.blend.json"));
  EXPECT_EQ(storage::read_blend_provenance(p.graph), p);
  std::string text = storage::format_blend_provenance(p);
  text.replace(text.find("0.25"), 4, "1.25");
  try {
    (void)storage::parse_blend_provenance(text, "x.blend.json");
    ADD_FAILURE() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("'t'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)storage::read_blend_provenance(tmp / "none.json"), MissingInput);
}

}  // namespace
}  // namespace topomorph
