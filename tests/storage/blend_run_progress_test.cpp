// SPDX-License-Identifier: GPL-3.0-or-later
// The read-only view of a blend run still writing: committed paths only, batches committed after
// open taken in by refresh(), a torn journal line ignored and never cut, damaged batches refused,
// and the same path facts and ranking the consolidated blends.h5 gives.
#include "storage/blend_run_progress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "core/blend/sample_blend_paths.h"
#include "core/common/errors.h"
#include "storage/blend_graph_codec.h"
#include "storage/blend_reader.h"
#include "storage/blend_store.h"
#include "storage/native_graph.h"
#include "storage/result_schema.h"
#include "tests/support/graph_builders.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

/// A chair blended into a table (seat → top, legs → legs) with 5 paths of 6 in-betweens, as one
/// pair of a run, or two pairs under other shape names.
struct RunFixture {
  StructureGraph source = testing::simple_chair();
  StructureGraph target = testing::simple_table();
  Correspondence correspondence;
  std::shared_ptr<const BlendPlan> plan;
  BlendOptions options{.paths = 5, .inbetweens = 6, .distinct = 0};
  RunFixture() {
    source.name = "chair";
    target.name = "table";
    correspondence = testing::chair_to_table_correspondence(source, target);
    plan = prepare_blend(source, target, correspondence);
  }
  [[nodiscard]] storage::BlendManifest manifest() const {
    storage::BlendManifest m;
    m.seed = 5;
    m.paths = static_cast<std::uint32_t>(options.paths);
    m.inbetweens = static_cast<std::uint32_t>(options.inbetweens);
    m.parameters = "blend.filter=1\n";
    for (const char* suffix : {"", "_b"}) {
      StructureGraph a = source, b = target;
      a.name += suffix;
      b.name += suffix;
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
      m.pairs.push_back(std::move(p));
    }
    return m;
  }
  [[nodiscard]] storage::BlendRecord record(std::uint32_t pair, std::size_t path) const {
    return storage::make_blend_record(pair, blend_path(*plan, path, path_seed(5 + pair, path), options));
  }
  [[nodiscard]] std::vector<storage::TaskRecord> tasks(std::uint32_t pair, std::initializer_list<std::size_t> paths) const {
    std::vector<storage::TaskRecord> out;
    for (std::size_t p : paths) out.push_back({pair * options.paths + p, storage::encode_blend_record(record(pair, p)), 0.0});
    return out;
  }
};

/// The consolidation rule of the tests: rank_paths over score and kept (failed paths last).
storage::BlendSelection rank_only(std::uint32_t, const std::vector<storage::BlendRecord>& records) {
  std::vector<BlendPath> paths;
  for (const auto& r : records) {
    BlendPath p;
    p.index = r.path;
    p.kept = r.ok ? r.kept : 0;
    p.score = r.ok ? r.score : -1.0;
    paths.push_back(p);
  }
  storage::BlendSelection s;
  for (std::size_t i : rank_paths(paths)) s.ranking.push_back(static_cast<std::uint32_t>(paths[i].index));
  return s;
}

void expect_same_path(const storage::BlendPathInfo& a, const storage::BlendRecord& r) {
  EXPECT_EQ(a.path, r.path);
  EXPECT_EQ(a.seed, r.seed);
  EXPECT_EQ(a.ok, r.ok);
  EXPECT_EQ(a.score, r.score);
  EXPECT_EQ(a.kept, r.kept);
  EXPECT_EQ(a.sampled, r.sampled);
  EXPECT_EQ(a.order.slots, r.order.slots);
}

std::uintmax_t size_of(const fs::path& p) { return fs::file_size(p); }

TEST(BlendRunProgress, ServesCommittedPathsOnlyAndTakesInBatchesCommittedAfterOpen) {
  const TempDir tmp;
  const RunFixture run;
  const fs::path dir = tmp / "run";
  storage::BlendStore store = storage::BlendStore::open(dir, run.manifest(), false);
  store.commit(run.tasks(0, {0, 2}));
  const auto view = storage::BlendRunProgress::open(dir, rank_only);
  EXPECT_EQ(view->task_total(), 10u);
  EXPECT_EQ(view->committed_count(), 2u);
  EXPECT_FALSE(view->published());
  ASSERT_EQ(view->find_pair("chair", "table"), std::optional<std::uint32_t>(0));
  EXPECT_EQ(view->find_pair("table", "chair"), std::nullopt);
  const auto before = view->pair(0);
  EXPECT_EQ(before->committed(), 2u);
  EXPECT_EQ(before->node_names().size(), run.plan->graph().nodes.size());
  for (std::uint32_t p : {0u, 2u}) {
    const storage::BlendRecord r = run.record(0, p);
    expect_same_path(before->paths()[p], r);
    EXPECT_EQ(before->record(p), r);
    const auto kept = before->inbetweens(p);
    ASSERT_EQ(kept.size(), r.inbetweens.size());
    storage::BlendPathKept most;
    most.count = static_cast<std::uint32_t>(kept.size());
    for (const auto& ib : kept) {
      most.global_symmetry = std::max(most.global_symmetry, ib.scores.global_symmetry);
      most.group_symmetry = std::max(most.group_symmetry, ib.scores.group_symmetry);
      most.contact = std::max(most.contact, ib.scores.contact);
    }
    EXPECT_EQ(before->kept(p), most);
    for (std::size_t k = 0; k < kept.size(); ++k) {
      EXPECT_EQ(kept[k].index, r.inbetweens[k].index);
      EXPECT_EQ(kept[k].t, r.inbetweens[k].t);
      EXPECT_EQ(kept[k].local_t, r.inbetweens[k].local_t);
      EXPECT_FALSE(kept[k].distinct);
      EXPECT_EQ(storage::format_native_graph(before->read_inbetween(p, kept[k].index)),
                storage::blend_graph_json(r.inbetweens[k].graph, "in-between"));
    }
  }
  EXPECT_EQ(before->ranking(), rank_only(0, std::vector<storage::BlendRecord>{run.record(0, 0), run.record(0, 2)}).ranking);
  // Uncommitted paths never appear: listed as not computed, no in-betweens, NotFound by index.
  EXPECT_FALSE(before->paths()[1].ok);
  EXPECT_EQ(before->paths()[1].error, "not computed");
  EXPECT_EQ(before->paths()[1].rank, 0xffffffffu);
  EXPECT_TRUE(before->inbetweens(1).empty());
  EXPECT_EQ(before->kept(1), storage::BlendPathKept{});
  EXPECT_THROW((void)before->inbetween_info(1, 0), NotFound);
  EXPECT_THROW((void)before->read_inbetween(1, 0), NotFound);
  EXPECT_THROW((void)before->inbetweens(5), NotFound);
  EXPECT_THROW((void)before->inbetween_info(0, 99), NotFound);
  EXPECT_EQ(view->pair(1)->committed(), 0u);
  EXPECT_FALSE(view->refresh());

  store.commit(run.tasks(0, {1, 4}));
  store.commit(run.tasks(1, {3}));
  EXPECT_TRUE(view->refresh());
  EXPECT_EQ(view->committed_count(), 5u);
  EXPECT_EQ(before->committed(), 2u) << "a snapshot never changes";
  const auto after = view->pair(0);
  EXPECT_EQ(after->committed(), 4u);
  expect_same_path(after->paths()[4], run.record(0, 4));
  EXPECT_EQ(view->pair(1)->record(3), run.record(1, 3));
  const auto listed = view->pairs();
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0].committed, 4u);
  EXPECT_EQ(listed[1].committed, 1u);
  EXPECT_EQ(listed[1].source, "chair_b");

  // Consolidated: the published file says what the view said, path for path.
  store.commit(run.tasks(0, {3}));
  store.commit(run.tasks(1, {0, 1, 2, 4}));
  store.consolidate(rank_only);
  EXPECT_TRUE(view->refresh());
  EXPECT_TRUE(view->published());
  for (std::uint32_t q = 0; q < 2; ++q) {
    const storage::BlendReader reader =
        storage::BlendReader::open(dir, q == 0 ? "chair" : "chair_b", q == 0 ? "table" : "table_b");
    const auto pair = view->pair(q);
    EXPECT_EQ(pair->ranking(), reader.ranking());
    for (std::uint32_t p = 0; p < 5; ++p) {
      EXPECT_EQ(pair->paths()[p].rank, reader.paths()[p].rank);
      expect_same_path(reader.paths()[p], pair->record(p));
      const auto kept = reader.inbetweens(p);
      ASSERT_EQ(kept.size(), pair->inbetweens(p).size());
      EXPECT_EQ(kept.size(), pair->kept(p).count);
      for (const auto& ib : kept)
        EXPECT_EQ(storage::format_native_graph(reader.read_inbetween(p, ib.index)),
                  storage::format_native_graph(pair->read_inbetween(p, ib.index)));
    }
  }
}

TEST(BlendRunProgress, IgnoresATornJournalLineAndNeverWritesTheRun) {
  const TempDir tmp;
  const RunFixture run;
  const fs::path dir = tmp / "run";
  {
    storage::BlendStore store = storage::BlendStore::open(dir, run.manifest(), false);
    store.commit(run.tasks(0, {0}));
  }
  const fs::path journal = dir / storage::schema::kJournalFile;
  {
    std::ofstream out(journal, std::ios::app | std::ios::binary);
    out << "commit 1 batch-00000001.h5 2 0123";  // a writer killed mid-append
  }
  const std::uintmax_t bytes = size_of(journal);
  const auto view = storage::BlendRunProgress::open(dir, rank_only);
  EXPECT_EQ(view->committed_count(), 1u);
  EXPECT_FALSE(view->refresh());
  EXPECT_EQ(size_of(journal), bytes) << "the reader cut the torn line";
  // The next writer cuts it and commits; the view takes the commit in.
  {
    storage::BlendStore store = storage::BlendStore::open(dir, run.manifest(), true);
    store.commit(run.tasks(0, {1, 2}));
  }
  EXPECT_TRUE(view->refresh());
  EXPECT_EQ(view->committed_count(), 3u);
  EXPECT_EQ(view->pair(0)->record(2), run.record(0, 2));
}

TEST(BlendRunProgress, RefusesADamagedBatchAndKeepsServingThePreviousState) {
  const TempDir tmp;
  const RunFixture run;
  const fs::path dir = tmp / "run";
  storage::BlendStore store = storage::BlendStore::open(dir, run.manifest(), false);
  store.commit(run.tasks(0, {0}));
  const auto view = storage::BlendRunProgress::open(dir, rank_only);
  store.commit(run.tasks(0, {1}));
  const fs::path second = storage::batch_path(dir, storage::batch_name(1));
  ASSERT_TRUE(fs::exists(second));
  {
    std::fstream f(second, std::ios::in | std::ios::out | std::ios::binary);
    const auto middle = static_cast<std::streamoff>(size_of(second) / 2);
    f.seekg(middle);
    const char c = static_cast<char>(f.get());
    f.seekp(middle);
    f.put(static_cast<char>(c ^ 0x5a));
  }
  EXPECT_THROW((void)view->refresh(), StoreError);
  EXPECT_EQ(view->committed_count(), 1u);
  EXPECT_EQ(view->pair(0)->committed(), 1u);
  EXPECT_THROW((void)storage::BlendRunProgress::open(dir, rank_only), StoreError);
  EXPECT_THROW((void)storage::BlendRunProgress::open(tmp / "none", rank_only), MissingInput);
}

}  // namespace
}  // namespace topomorph
