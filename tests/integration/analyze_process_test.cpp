// SPDX-License-Identifier: GPL-3.0-or-later
// `topomorph analyze` as users run it: a generated collection through the real `allpairs` (method
// baseline) and `analyze` processes; the file's layout through h5ls / h5dump, reruns that replace
// it atomically with identical bytes, damage found by `store check`, usage errors, stores without
// results, partial stores, and `store nearest` by the analysis' distance.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/collection/nearest_shapes.h"
#include "storage/allpairs_store.h"
#include "storage/analysis_store.h"
#include "storage/file_util.h"
#include "storage/run_journal.h"
#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;
namespace fs = std::filesystem;
using nlohmann::json;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
std::string bin() { return q(topomorph_binary()); }

CommandResult analyze(const fs::path& store, const std::string& extra = "", bool as_json = false) {
  return run_command(bin() + " --log-level warn" + (as_json ? " --json" : "") + " analyze " + q(store) + " " + extra);
}

std::string bytes(const fs::path& store) { return storage::read_file(store / "analysis" / "analysis.h5"); }

ino_t inode(const fs::path& file) {
  struct stat st {};
  return ::stat(file.c_str(), &st) == 0 ? st.st_ino : 0;
}

/// h5ls -r output as name → description ("Dataset {45}", "Group").
std::map<std::string, std::string> h5ls(const fs::path& file) {
  std::map<std::string, std::string> out;
  std::istringstream in(run_command("h5ls -r " + q(file)).out);
  std::string name, rest;
  while (in >> name && std::getline(in, rest)) out[name] = rest.substr(rest.find_first_not_of(' '));
  return out;
}

class AnalyzeProcess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("topomorph-analyze");
    // 5 categories × 3 shapes with labels and collection.json, all 105 pairs by the baseline.
    const auto g = run_command(bin() + " --log-level warn generate --count 3 --seed 7 --out " + q(collection()));
    ASSERT_EQ(g.exit_code, 0) << g.err;
    const auto a = run_command(bin() + " --log-level warn allpairs --collection " + q(collection()) + " --out " + q(reference()) +
                               " --method baseline --threads 1");
    ASSERT_EQ(a.exit_code, 0) << a.err;
    const auto r = analyze(reference());
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path collection() { return dir_->path() / "collection"; }
  static fs::path reference() { return dir_->path() / "reference"; }
  /// A copy of the reference store (with its analysis) to change.
  static fs::path copy(const std::string& name) {
    const fs::path to = dir_->path() / name;
    fs::copy(reference(), to, fs::copy_options::recursive);
    return to;
  }
  static TempDir* dir_;
};
TempDir* AnalyzeProcess::dir_ = nullptr;

TEST_F(AnalyzeProcess, WritesEveryDocumentedDatasetReadableByH5dump) {
  const fs::path file = reference() / "analysis" / "analysis.h5";
  const auto ls = h5ls(file);
  for (const char* name : {"/shapes/names",
                           "/shapes/category",
                           "/categories/names",
                           "/distance/matrix",
                           "/distance/uncovered_share",
                           "/retrieval/scores",
                           "/medoids/sets",
                           "/medoids/k_medoids",
                           "/medoids/k_assignment",
                           "/clusters/cluster",
                           "/clusters/dendrogram",
                           "/clusters/silhouette_by_count",
                           "/parts/shape_offsets",
                           "/parts/class",
                           "/parts/sets",
                           "/parts/scores",
                           "/embedding/points",
                           "/embedding/edges",
                           "/embedding/representative",
                           "/transitive/pairs",
                           "/transitive/row_offsets",
                           "/transitive/path_shapes",
                           "/transitive/part_pairs",
                           "/transitive/scores"})
    EXPECT_TRUE(ls.contains(name)) << name;
  EXPECT_EQ(ls.at("/distance/matrix"), "Dataset {15, 15}");
  EXPECT_EQ(ls.at("/embedding/points"), "Dataset {15, 2}");
  EXPECT_EQ(ls.at("/categories/names"), "Dataset {5}");
  EXPECT_EQ(ls.at("/retrieval/scores"), "Dataset {18}");  // 3 distances × (5 categories + all)
  // Compound rows, fixed strings and attributes as h5dump shows them.
  const auto medoids = run_command("h5dump -d /medoids/sets " + q(file));
  ASSERT_EQ(medoids.exit_code, 0) << medoids.err;
  EXPECT_NE(medoids.out.find("\"distance_sum\""), std::string::npos);
  const auto root = run_command("h5dump -a /format -a /distance " + q(file));
  ASSERT_EQ(root.exit_code, 0) << root.err;
  EXPECT_NE(root.out.find("\"topomorph-analysis\""), std::string::npos);
  EXPECT_NE(root.out.find("\"covered\""), std::string::npos);
  const auto manifest = json::parse(storage::read_file(reference() / "analysis" / "manifest.json"));
  EXPECT_EQ(manifest["format"], "topomorph-analysis");
  EXPECT_EQ(manifest["analyses"], json({"clusters", "embedding", "medoids", "parts", "transitive"}));
  EXPECT_EQ(manifest["source"]["pairs"], 105);
  EXPECT_TRUE(fs::is_regular_file(reference() / "analysis" / "journal.log"));
}

TEST_F(AnalyzeProcess, SummaryGivesTheMedoidOfEveryCategoryAndEveryFigure) {
  const auto r = analyze(copy("summary"), "", true);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["distance"], "covered");
  EXPECT_EQ(j["categories"]["names"], json({"airplane", "bed", "chair", "table", "velocipede"}));
  std::map<std::string, std::string> per_category;
  for (const json& m : j["medoids"])
    if (m["set"] == "category") per_category[m["category"]] = m["medoid"];
  ASSERT_EQ(per_category.size(), 5u);
  for (const auto& [category, medoid] : per_category) EXPECT_TRUE(medoid.starts_with(category + "_")) << medoid;
  EXPECT_EQ(j["k_medoids"]["k"], 5);  // the number of categories
  EXPECT_EQ(j["ranking"].size(), 18u);
  EXPECT_GT(j["clusters"]["count"].get<int>(), 1);
  EXPECT_GT(j["embedding"]["stress"].get<double>(), 0.0);
  EXPECT_EQ(j["part_classes"]["scores"].size(), 6u);  // 5 categories and the mean
  EXPECT_EQ(j["transitive"]["pairs_considered"], 105);
  EXPECT_EQ(j["transitive"]["scores"].back()["pairs"], 15);  // 5 categories × 3 same-category pairs
  // The text summary names the medoids too.
  const auto text = analyze(copy("summary-text"));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("medoid of chair:"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("transitive correspondences: 105 pairs"), std::string::npos) << text.out;
}

TEST_F(AnalyzeProcess, RerunReplacesTheFileAtomicallyWithIdenticalBytes) {
  const fs::path store = copy("rerun");
  const fs::path file = store / "analysis" / "analysis.h5";
  const ino_t before = inode(file);
  // A temporary file left by a run that was killed does not disturb readers and is overwritten.
  write_text(store / "analysis" / ".analysis.h5.tmp", "half a file");
  const auto check = run_command(bin() + " store check " + q(store));
  EXPECT_EQ(check.exit_code, 0) << check.out;
  ASSERT_EQ(analyze(store).exit_code, 0);
  EXPECT_EQ(bytes(store), bytes(reference()));
  EXPECT_NE(inode(file), before);  // a new file renamed over the old, never rewritten in place
  EXPECT_FALSE(fs::exists(store / "analysis" / ".analysis.h5.tmp"));
  EXPECT_EQ(storage::read_journal(store / "analysis" / "journal.log").entries.size(), 2u);
  // Other parameters replace the analysis as a whole; the manifest and the file agree.
  ASSERT_EQ(analyze(store, "-k 2 --medoids").exit_code, 0);
  EXPECT_NE(bytes(store), bytes(reference()));
  const auto a = storage::AnalysisReader::open(store);
  EXPECT_EQ(a->manifest().analyses, (std::vector<std::string>{"clusters", "medoids"}));
  EXPECT_EQ(a->k_medoids().medoids.size(), 2u);
  EXPECT_NE(a->manifest().parameters.find("k_medoids.k=2\n"), std::string::npos);
  EXPECT_TRUE(a->transitive_summary().pairs_chosen == 0 && a->embedding().points.empty());
  EXPECT_FALSE(h5ls(file).contains("/transitive"));
  const auto info = run_command(bin() + " --json store info " + q(store));
  ASSERT_EQ(info.exit_code, 0);
  EXPECT_EQ(json::parse(info.out)["analysis"]["analyses"], json({"clusters", "medoids"}));
  EXPECT_EQ(run_command(bin() + " store check " + q(store)).exit_code, 0);
}

void flip_byte(const fs::path& path, std::uintmax_t offset) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.get(c);
  f.seekp(static_cast<std::streamoff>(offset));
  f.put(static_cast<char>(~c));
}

TEST_F(AnalyzeProcess, DamagedAnalysisIsFoundByStoreCheckAndRepairedByARerun) {
  const fs::path store = copy("damaged");
  const fs::path file = store / "analysis" / "analysis.h5";
  flip_byte(file, fs::file_size(file) - 100);
  const auto check = run_command(bin() + " store check " + q(store));
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_NE(check.out.find("problem: analysis: "), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("differs from its journaled hash"), std::string::npos) << check.out;
  const auto info = run_command(bin() + " store info " + q(store));
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_NE(info.out.find("analysis: not served"), std::string::npos) << info.out;
  const auto nearest = run_command(bin() + " store nearest " + q(store) + " chair_000 -k 2");
  EXPECT_EQ(nearest.exit_code, 0) << nearest.err;  // computed from the store, not from the damaged file
  ASSERT_EQ(analyze(store).exit_code, 0);
  EXPECT_EQ(run_command(bin() + " store check " + q(store)).exit_code, 0);
  EXPECT_EQ(bytes(store), bytes(reference()));
}

TEST_F(AnalyzeProcess, UnknownDistanceIsAUsageErrorNamingTheFlag) {
  const auto r = analyze(reference(), "--distance geodesic");
  EXPECT_EQ(r.exit_code, 64);
  EXPECT_NE(r.err.find("--distance"), std::string::npos) << r.err;
  const auto n = run_command(bin() + " store nearest " + q(reference()) + " --distance geodesic");
  EXPECT_EQ(n.exit_code, 64);
  EXPECT_NE(n.err.find("--distance"), std::string::npos) << n.err;
  EXPECT_EQ(analyze(reference(), "--edge-quantile 2").exit_code, 64);
}

TEST_F(AnalyzeProcess, StoreWithoutResultsNamesTheCommandThatMakesThem) {
  const fs::path empty = dir_->path() / "not-a-store";
  fs::create_directories(empty);
  const auto none = analyze(empty);
  EXPECT_EQ(none.exit_code, 66);
  EXPECT_NE(none.err.find("topomorph allpairs"), std::string::npos) << none.err;
  // A store whose run committed nothing yet.
  const fs::path fresh = dir_->path() / "no-pairs";
  {
    const storage::AllPairsManifest m = storage::read_allpairs_manifest(reference());
    (void)storage::AllPairsStore::open(fresh, m, false);
  }
  const auto nothing = analyze(fresh);
  EXPECT_EQ(nothing.exit_code, 66);
  EXPECT_NE(nothing.err.find("no computed pairs yet; run `topomorph allpairs"), std::string::npos) << nothing.err;
  EXPECT_FALSE(fs::exists(fresh / "analysis" / "analysis.h5"));
}

TEST_F(AnalyzeProcess, SameBytesFromStoresComputedWithOtherThreadsAndShards) {
  const fs::path other = dir_->path() / "threads";
  const auto a = run_command(bin() + " --log-level warn allpairs --collection " + q(collection()) + " --out " + q(other) +
                             " --method baseline --threads 2 --shard-size 3 --batch-pairs 7");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(analyze(other).exit_code, 0);
  EXPECT_EQ(bytes(other), bytes(reference()));
}

TEST_F(AnalyzeProcess, NearestByDefaultUsesTheCoveredDistanceTheAnalysisStores) {
  const auto a = storage::AnalysisReader::open(reference());
  for (const char* distance : {"", "--distance covered"}) {
    const auto r = run_command(bin() + " --json store nearest " + q(reference()) + " table_001 -k 3 " + distance);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json row = json::parse(r.out).at(0);
    const std::uint32_t id = static_cast<std::uint32_t>(
        std::find(a->shapes().names.begin(), a->shapes().names.end(), "table_001") - a->shapes().names.begin());
    const auto want = nearest_shapes(a->distance_row(id), id, 3);
    ASSERT_EQ(row["nearest"].size(), want.size());
    for (std::size_t k = 0; k < want.size(); ++k) {
      EXPECT_EQ(row["nearest"][k]["shape"], a->shapes().names[want[k].shape]);
      EXPECT_EQ(row["nearest"][k]["distance"].get<double>(), want[k].distance);
    }
  }
  // energy: the store's own distance, as before.
  const auto e = run_command(bin() + " --json store nearest " + q(reference()) + " table_001 -k 1 --distance energy");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto c = run_command(bin() + " --json store nearest " + q(reference()) + " table_001 -k 1");
  EXPECT_NE(json::parse(e.out).at(0)["nearest"][0]["distance"], json::parse(c.out).at(0)["nearest"][0]["distance"]);
}

TEST_F(AnalyzeProcess, PartialStoreIsAnalysedThenReportedStaleOnceItGrows) {
  const fs::path store = dir_->path() / "partial";
  const std::string allpairs = bin() + " --log-level warn allpairs --collection " + q(collection()) + " --out " + q(store) +
                               " --method baseline --threads 1";
  ASSERT_EQ(run_command(allpairs + " --limit-pairs 40").exit_code, 0);
  const auto r = analyze(store, "", true);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["pairs"]["read"], 40);
  EXPECT_EQ(j["pairs"]["complete"], false);
  ASSERT_EQ(run_command(allpairs + " --resume").exit_code, 0);
  const auto check = run_command(bin() + " store check " + q(store));
  EXPECT_EQ(check.exit_code, 0) << check.out;
  EXPECT_NE(check.out.find("note: analysis was computed from 40 pairs"), std::string::npos) << check.out;
  const auto info = run_command(bin() + " --json store info " + q(store));
  EXPECT_EQ(json::parse(info.out)["analysis"]["stale"], true);
  ASSERT_EQ(analyze(store).exit_code, 0);
  EXPECT_EQ(json::parse(run_command(bin() + " --json store info " + q(store)).out)["analysis"]["stale"], false);
  EXPECT_EQ(bytes(store), bytes(reference()));
}

// `topomorph bench analyze` on a small workload: every analysis the issue names is measured (time,
// peak memory of its own process), each repeats its result digest on the second run, and the store
// study runs `analyze` end to end on the workload's store.
TEST(BenchAnalyze, MeasuresEveryAnalysisTwiceWithRepeatedDigests) {
  const TempDir work("topomorph-bench-analyze");
  const auto r = run_command(bin() + " --json bench analyze --shapes 40 --store --work " + q(work.path()));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["shapes"], 40);
  std::map<std::string, json> steps;
  for (const json& s : j["steps"]) steps[s["step"].get<std::string>()] = s;
  for (const char* name : {"medoid of the whole set", "k-medoids k = 12 (FastPAM1)", "MDS (2-D) + Kruskal stress-1",
                           "part clustering (MCL) of the graph", "topomorph analyze (every analysis)"}) {
    ASSERT_EQ(steps.count(name), 1U) << name << "\n" << r.out;
    EXPECT_TRUE(steps[name]["repeatable"].get<bool>()) << name;
    EXPECT_GT(steps[name]["peak_mib"].get<double>(), 0.0) << name;
  }
  const fs::path store = work.path() / "scale-store-40";
  EXPECT_EQ(run_command(bin() + " store check " + q(store)).exit_code, 0);
  EXPECT_TRUE(fs::exists(store / "analysis" / "analysis.h5"));
  // Fewer than 3 shapes is a usage error.
  EXPECT_EQ(run_command(bin() + " bench analyze --shapes 2").exit_code, 64);
}

}  // namespace
}  // namespace topomorph
