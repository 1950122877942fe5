// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of storage/analysis_store.h (the analysis run of a store: written section by section,
// published atomically with its hash journaled, read back), storage/analysis_check.h and
// storage/store_labels.h.
#include "storage/analysis_store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "core/common/errors.h"
#include "core/common/pair_index.h"
#include "storage/allpairs_store.h"
#include "storage/analysis_check.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/labels_io.h"
#include "storage/native_graph.h"
#include "storage/run_journal.h"
#include "storage/store_labels.h"
#include "tests/support/store_fixtures.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::storage;
using topomorph::testing::TempDir;
namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A consolidated store of n fixture shapes and pairs.
AllPairsManifest make_store(const fs::path& dir, std::uint32_t n) {
  const AllPairsManifest m = topomorph::testing::small_manifest(n, "baseline", 3);
  auto store = AllPairsStore::open(dir, m, false);
  store.commit_records(topomorph::testing::fixture_pairs(n));
  store.consolidate({});
  return m;
}

AnalysisManifest analysis_manifest(const fs::path& dir, const AllPairsManifest& m, std::vector<std::string> analyses) {
  AnalysisManifest a;
  a.source_results_hash = last_publish(read_journal(dir / "journal.log"), "results.h5")->hash;
  a.analyses = std::move(analyses);
  a.distance = "energy";
  a.parameters = "distance=energy\nk_medoids.k=2\n";
  a.collection_fingerprint = m.fingerprint();
  a.allpairs_run_fingerprint = m.run_fingerprint();
  a.method = m.method;
  a.seed = m.seed;
  a.shape_count = static_cast<std::uint32_t>(m.shapes.size());
  a.pair_total = pair_count(m.shapes.size());
  a.source_pairs = a.pair_total;
  a.category_source = "none";
  a.tool_version = "test";
  return a;
}

/// The energy matrix of the fixture pairs (NaN where they failed) and uncovered shares of 0.25.
void write_distance(AnalysisWriter& w, std::uint32_t n) {
  std::vector<double> d(std::size_t{n} * n, kNaN), u(std::size_t{n} * n, kNaN);
  for (std::uint32_t i = 0; i < n; ++i) d[i * n + i] = u[i * n + i] = 0.0;
  for (const PairRecord& r : topomorph::testing::fixture_pairs(n))
    if (r.ok) {
      d[r.source * n + r.target] = d[r.target * n + r.source] = r.energy;
      u[r.source * n + r.target] = u[r.target * n + r.source] = 0.25;
    }
  w.write_distance(d, u, 0.5, "balanced");
}

AnalysisShapes shapes_of(const AllPairsManifest& m) {
  AnalysisShapes s;
  for (const auto& x : m.shapes) s.names.push_back(x.name);
  s.category.assign(m.shapes.size(), schema::kNoCategory);
  return s;
}

void write_all(const fs::path& dir, const AllPairsManifest& m) {
  const std::uint32_t n = static_cast<std::uint32_t>(m.shapes.size());
  auto w = AnalysisWriter::create(dir, analysis_manifest(dir, m, {"medoids", "clusters", "transitive"}));
  w.write_shapes(shapes_of(m));
  write_distance(w, n);
  w.write_retrieval(5, {});
  ShapeClusterRecord c;
  c.count = 2;
  c.cut = "count";
  for (std::uint32_t i = 0; i < n; ++i) c.cluster.push_back(i % 2);
  // Merge 0 joins shapes 0 and 1; merge t > 0 joins shape t + 1 to the cluster of merge t − 1.
  c.dendrogram.push_back({0, 1, 0.0, 2});
  for (std::uint32_t t = 1; t + 1 < n; ++t) c.dendrogram.push_back({t + 1, n + t - 1, 0.1 * t, t + 2});
  w.write_clusters(c);
  KMedoidsRecord k;
  k.medoids = {0, 1};
  for (std::uint32_t i = 0; i < n; ++i) k.assignment.push_back(i % 2);
  w.write_medoids({{0, 0, 0, n, 0, 1.5}, {2, 1, 1, n / 2, 0, 0.5}}, k);
  // Two transitive pairs: (0, 2) through 1 and (1, 3) through 0 and 2.
  w.begin_transitive({6, 4, 2, 3, 16, 1.0, 0.0}, 3 + 4, 3);
  const std::vector<std::size_t> p1{0, 1, 2}, p2{1, 0, 2, 3};
  const std::vector<PartPair> c1{{PartId(0), PartId(1)}}, c2{{PartId(0), PartId(0)}, {PartId(1), PartId(2)}};
  w.add_transitive(0, 2, 0.9, 0.3, p1, c1);
  w.add_transitive(1, 3, kNaN, 0.7, p2, c2);
  w.end_transitive({});
  w.publish();
}

TEST(AnalysisStore, RoundTripsEverySectionAndPublishesWithItsHash) {
  const TempDir tmp;
  const fs::path dir = tmp / "store";
  const AllPairsManifest m = make_store(dir, 5);
  write_all(dir, m);
  const fs::path file = dir / "analysis" / "analysis.h5";
  ASSERT_TRUE(fs::exists(file));
  EXPECT_FALSE(fs::exists(dir / "analysis" / ".analysis.h5.tmp"));
  const Journal journal = read_journal(dir / "analysis" / "journal.log");
  ASSERT_EQ(journal.entries.size(), 1u);
  EXPECT_EQ(journal.entries[0].hash, file_hash(file));

  const auto a = AnalysisReader::open(dir);
  EXPECT_EQ(a->manifest(), analysis_manifest(dir, m, {"medoids", "clusters", "transitive"}));
  EXPECT_EQ(read_file(dir / "analysis" / "manifest.json"), format_analysis_manifest(a->manifest()));
  EXPECT_EQ(a->shapes().names[3], "shape3");
  EXPECT_EQ(a->distance_row(1)[2], topomorph::testing::fixture_pair(1, 2).energy);
  EXPECT_TRUE(std::isnan(a->distance_row(0)[4]));  // (0 + 4) % 5 == 4: failed
  EXPECT_EQ(a->uncovered_row(2)[1], 0.25);
  EXPECT_EQ(a->clusters().count, 2u);
  EXPECT_EQ(a->k_medoids().medoids, (std::vector<std::uint32_t>{0, 1}));
  ASSERT_EQ(a->medoids().size(), 2u);
  EXPECT_EQ(double{a->medoids()[1].distance_sum}, 0.5);  // a copy: the row is packed (HDF5 layout)
  EXPECT_EQ(a->transitive_summary().pairs_chosen, 2u);
  const auto t = a->transitive(2, 0);  // seen from shape 2
  ASSERT_TRUE(t);
  EXPECT_EQ(t->path, (std::vector<std::uint32_t>{2, 1, 0}));
  EXPECT_EQ(t->part_pairs, (std::vector<PartPair>{{PartId(1), PartId(0)}}));
  const auto row = a->transitive_row(1);
  ASSERT_EQ(row.size(), 1u);
  EXPECT_EQ(row[0].path, (std::vector<std::uint32_t>{1, 0, 2, 3}));
  EXPECT_TRUE(std::isnan(row[0].row.direct_distance));
  EXPECT_FALSE(a->transitive(0, 1));
  EXPECT_THROW((void)a->distance_row(5), NotFound);
  EXPECT_TRUE(a->embedding().points.empty());  // not run
}

TEST(AnalysisStore, RerunGivesIdenticalBytesAndAnAbandonedWriterLeavesNothing) {
  const TempDir tmp;
  const fs::path dir = tmp / "store";
  const AllPairsManifest m = make_store(dir, 5);
  write_all(dir, m);
  const std::string first = read_file(dir / "analysis" / "analysis.h5");
  write_all(dir, m);
  EXPECT_EQ(read_file(dir / "analysis" / "analysis.h5"), first);
  EXPECT_EQ(read_journal(dir / "analysis" / "journal.log").entries.size(), 2u);
  {
    // A run that fails midway (here: one path shape too few) publishes nothing.
    auto w = AnalysisWriter::create(dir, analysis_manifest(dir, m, {"transitive"}));
    w.write_shapes(shapes_of(m));
    write_distance(w, 5);
    w.begin_transitive({10, 1, 1, 3, 16, 1.0, 0.0}, 4, 0);
    const std::vector<std::size_t> p{0, 1, 2};
    w.add_transitive(0, 2, 1.0, 0.5, p, {});
    EXPECT_THROW(w.end_transitive({}), StoreError);
    EXPECT_THROW(w.add_transitive(0, 1, 1.0, 0.5, p, {}), InvalidInput);  // out of order
  }
  EXPECT_FALSE(fs::exists(dir / "analysis" / ".analysis.h5.tmp"));
  EXPECT_EQ(read_file(dir / "analysis" / "analysis.h5"), first);
  EXPECT_TRUE(check_analysis(dir).problems.empty());
}

void flip_byte(const fs::path& path, std::uintmax_t offset) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.get(c);
  f.seekp(static_cast<std::streamoff>(offset));
  f.put(static_cast<char>(~c));
}

TEST(AnalysisCheck, FindsDamageStaleManifestsAndDisagreementWithTheStore) {
  const TempDir tmp;
  const fs::path dir = tmp / "store";
  const AllPairsManifest m = make_store(dir, 5);
  EXPECT_FALSE(check_analysis(dir).present);
  write_all(dir, m);
  const AnalysisCheck good = check_analysis(dir);
  EXPECT_TRUE(good.present);
  EXPECT_TRUE(good.problems.empty()) << good.problems.front();
  // manifest.json edited (or left by a rerun stopped after publishing).
  const fs::path manifest = dir / "analysis" / "manifest.json";
  const std::string text = read_file(manifest);
  topomorph::testing::write_text(manifest, text + " ");
  ASSERT_FALSE(check_analysis(dir).problems.empty());
  EXPECT_NE(check_analysis(dir).problems.front().find("differs from analysis.h5's own copy"), std::string::npos);
  topomorph::testing::write_text(manifest, text);
  // One flipped byte: caught by the hash before HDF5 reads the file.
  const fs::path file = dir / "analysis" / "analysis.h5";
  flip_byte(file, fs::file_size(file) / 2);
  const AnalysisCheck damaged = check_analysis(dir);
  ASSERT_EQ(damaged.problems.size(), 1u);
  EXPECT_NE(damaged.problems[0].find("differs from its journaled hash"), std::string::npos);
  EXPECT_THROW((void)AnalysisReader::open(dir), StoreError);
  flip_byte(file, fs::file_size(file) / 2);
  EXPECT_TRUE(check_analysis(dir).problems.empty());
  // A distance that disagrees with the store.
  {
    auto w = AnalysisWriter::create(dir, analysis_manifest(dir, m, {}));
    w.write_shapes(shapes_of(m));
    std::vector<double> d(25, 0.0), u(25, 0.0);
    w.write_distance(d, u, 0.5, "balanced");
    w.publish();
  }
  const AnalysisCheck wrong = check_analysis(dir);
  ASSERT_FALSE(wrong.problems.empty());
  EXPECT_NE(wrong.problems.front().find("analysis: pair (0, 1): distance 0 but the stored energies"), std::string::npos)
      << wrong.problems.front();
}

TEST(AnalysisReader, NamesTheCommandWhenThereIsNoAnalysis) {
  const TempDir tmp;
  make_store(tmp / "store", 3);
  try {
    (void)AnalysisReader::open(tmp / "store");
    FAIL();
  } catch (const MissingInput& e) {
    EXPECT_NE(std::string(e.what()).find("run `topomorph analyze"), std::string::npos);
  }
  EXPECT_THROW((void)AnalysisReader::open(tmp / "nothing"), MissingInput);
  EXPECT_THROW((void)AnalysisWriter::create(tmp / "nothing", AnalysisManifest{}), StoreError);
}

TEST(StoreLabels, CategoriesFromFoldersOrCollectionFileAndLabelsAllOrNothing) {
  const TempDir tmp;
  AllPairsManifest m = topomorph::testing::small_manifest(4, "baseline", 0);
  const std::vector<StructureGraph> graphs = store_graphs(m);
  // Shapes in two folders below a shared one, labels beside three of them.
  fs::create_directories(tmp / "c" / "tables");
  fs::create_directories(tmp / "c" / "chairs");
  for (std::size_t i = 0; i < 4; ++i) {
    const fs::path file = tmp / "c" / (i < 2 ? "tables" : "chairs") / (m.shapes[i].name + ".json");
    m.shapes[i].source_path = file.string();
    PartLabels labels(graphs[i].part_count(), "leg");
    if (i != 3) write_labels(labels, graphs[i], labels_path_for(file));
  }
  StoreLabels found = find_store_labels(m, graphs);
  EXPECT_EQ(found.category_source, CategorySource::Folders);
  EXPECT_EQ(found.categories, (std::vector<std::string>{"tables", "tables", "chairs", "chairs"}));
  EXPECT_TRUE(found.part_labels.empty());
  EXPECT_EQ(found.labels_found, 3u);
  EXPECT_NE(found.labels_problem.find("labels of 3 of 4 shapes"), std::string::npos);
  write_labels(PartLabels(graphs[3].part_count(), "seat"), graphs[3], labels_path_for(m.shapes[3].source_path));
  found = find_store_labels(m, graphs);
  ASSERT_EQ(found.part_labels.size(), 4u);
  EXPECT_EQ(found.part_labels[3][PartId(0)], "seat");
  // A collection.json above the shapes names their categories.
  topomorph::testing::write_text(tmp / "c" / "collection.json",
                                 R"({"format": "topomorph-collection", "shapes": [{"name": "shape0", "category": "a"},
                                 {"name": "shape1", "category": "b"}, {"name": "shape2", "category": "a"},
                                 {"name": "shape3", "category": "b"}]})");
  found = find_store_labels(m, graphs);
  EXPECT_EQ(found.category_source, CategorySource::CollectionFile);
  EXPECT_EQ(found.categories, (std::vector<std::string>{"a", "b", "a", "b"}));
  // All in one folder, nothing else known: no categories.
  for (auto& s : m.shapes) s.source_path = (tmp / "flat" / (s.name + ".json")).string();
  found = find_store_labels(m, graphs);
  EXPECT_EQ(found.category_source, CategorySource::None);
  EXPECT_EQ(found.categories, std::vector<std::string>(4, ""));
}

}  // namespace
}  // namespace topomorph
