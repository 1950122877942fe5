// SPDX-License-Identifier: GPL-3.0-or-later
// `topomorph correspond` and `topomorph evaluate`, run as a user would: the JSON contract, the
// collection round trip (predictions on disk score the same as in memory), exit codes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "storage/labels_io.h"
#include "storage/shape_io.h"
#include "tests/support/graph_builders.h"
#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

CommandResult topomorph(const std::string& args) { return run_command("'" + topomorph_binary().string() + "' " + args); }
std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

void add_shape(const std::filesystem::path& dir, const std::string& category, StructureGraph g, const std::string& name,
               const std::vector<std::string>& labels) {
  g.name = name;
  PartLabels l;
  for (const auto& s : labels) l.push_back(s);
  const auto file = dir / category / (name + ".json");
  storage::write_shape(g, file);
  storage::write_labels(l, g, storage::labels_path_for(file));
}

/// Two categories built from the test builders: chairs (three poses / variants) and tables (two).
void write_collection(const std::filesystem::path& dir) {
  const std::vector<std::string> chair{"seat",           "back.panel",    "leg.front.left", "leg.front.right",
                                       "leg.back.right", "leg.back.left", "back.post.left", "back.post.right"};
  add_shape(dir, "chair", simple_chair(), "chair_a", chair);
  StructureGraph turned = simple_chair();
  Affine3 map = Affine3::Identity();
  map.rotate(Eigen::AngleAxisd(3.14159265358979, Vec3::UnitZ()));
  map.scale(1.3);
  turned.transform(map);
  add_shape(dir, "chair", turned, "chair_b", chair);
  StructureGraph stretched = simple_chair();
  for (Part& p : stretched.parts)
    for (Vec3& c : p.controls()) c.z() *= 1.4;
  add_shape(dir, "chair", stretched, "chair_c", chair);
  const std::vector<std::string> table{"top", "leg.front.left", "leg.front.right", "leg.back.right", "leg.back.left"};
  add_shape(dir, "table", simple_table(), "table_a", table);
  StructureGraph wide = simple_table();
  for (Part& p : wide.parts)
    for (Vec3& c : p.controls()) c.x() *= 1.5;
  add_shape(dir, "table", wide, "table_b", table);
  write_text(dir / "collection.json", "{}");  // top-level files are not categories
}

std::string sample() { return quoted(source_dir() / "deploy" / "samples" / "bar_stool.json"); }

TEST(CorrespondCli, JsonContractOnTheShippedSample) {
  const auto r = topomorph("--json correspond --method baseline " + sample() + " " + sample());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::ordered_json::parse(r.out);
  std::vector<std::string> keys;
  for (const auto& [k, v] : doc.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"source", "target", "method", "energy", "pairs", "unmatched_source",
                                            "unmatched_target", "seconds"}));
  EXPECT_EQ(doc["source"], "bar_stool");
  EXPECT_EQ(doc["method"], "baseline");
  EXPECT_DOUBLE_EQ(doc["energy"].get<double>(), 0.0);
  ASSERT_EQ(doc["pairs"].size(), 7u);
  for (const auto& p : doc["pairs"]) {
    ASSERT_TRUE(p.is_array() && p.size() == 2);
    EXPECT_EQ(p[0], p[1]);  // itself: identity, by the file's part names
  }
  EXPECT_TRUE(doc["unmatched_source"].empty());
  EXPECT_GE(doc["seconds"].get<double>(), 0.0);
}

TEST(CorrespondCli, RealChairPairJsonAndTable) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const std::string pair = quoted(dir / "Source" / "SimpleChair1.xml") + " " + quoted(dir / "Target" / "shortChair01.xml");
  const auto r = topomorph("--json correspond --method baseline " + pair);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["source"], "SimpleChair1");
  EXPECT_EQ(doc["target"], "shortChair01");
  EXPECT_EQ(doc["pairs"].size() + doc["unmatched_source"].size() >= 12u, true);
  const auto table = topomorph("correspond --method baseline " + pair);
  ASSERT_EQ(table.exit_code, 0);
  EXPECT_NE(table.out.find("LegFrontLeft"), std::string::npos);
  const auto scored =
      topomorph("--json evaluate --method baseline --truth " + quoted(dir / "correspondence.txt") + " --source " +
                quoted(dir / "Source" / "SimpleChair1.xml") + " --target " + quoted(dir / "Target" / "shortChair01.xml"));
  ASSERT_EQ(scored.exit_code, 0) << scored.err;
  const auto s = nlohmann::json::parse(scored.out);
  EXPECT_EQ(s["truth_pairs"], 10);
  EXPECT_GT(s["methods"][0]["precision"].get<double>(), 0.5);
  // GeoTopo is not wired in yet: a failed task is an internal error naming the shapes.
  const auto geotopo = topomorph("correspond --method geotopo " + pair);
  if (geotopo.exit_code != 0) {
    EXPECT_NE(geotopo.err.find("SimpleChair1"), std::string::npos) << geotopo.err;
  }
}

TEST(EvaluateCli, CollectionOnDiskScoresLikeInMemory) {
  const TempDir tmp;
  write_collection(tmp / "bench");
  const auto run = topomorph("correspond --method baseline --collection " + quoted(tmp / "bench") + " --out " +
                             quoted(tmp / "pred") + " --threads 2");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* f : {"chair/chair_a__chair_b.json", "chair/chair_c__chair_a.json", "table/table_b__table_a.json"})
    EXPECT_TRUE(std::filesystem::exists(tmp / "pred" / f)) << f;
  EXPECT_FALSE(std::filesystem::exists(tmp / "pred" / "chair" / "chair_a__table_a.json"));

  const auto disk = topomorph("--json evaluate " + quoted(tmp / "pred") + " --collection " + quoted(tmp / "bench"));
  ASSERT_EQ(disk.exit_code, 0) << disk.err;
  const auto memory = topomorph("--json evaluate --method baseline --collection " + quoted(tmp / "bench") + " --threads 1");
  ASSERT_EQ(memory.exit_code, 0) << memory.err;
  auto a = nlohmann::json::parse(disk.out), b = nlohmann::json::parse(memory.out);
  EXPECT_EQ(a["pairs"], 8);  // 3·2 chair pairs + 2·1 table pairs
  ASSERT_EQ(a["methods"].size(), 1u);
  EXPECT_EQ(a["methods"][0]["method"], "baseline");
  a["methods"][0].erase("from");
  b["methods"][0].erase("from");
  EXPECT_EQ(a, b);
  const auto& chair = a["methods"][0]["categories"][0];
  EXPECT_EQ(chair["category"], "chair");
  EXPECT_EQ(chair["pairs"], 6);
  // Chairs in other poses and proportions are still matched part for part.
  EXPECT_GT(chair["fine"]["precision"].get<double>(), 0.7);
  EXPECT_GE(chair["coarse"]["precision"].get<double>(), chair["fine"]["precision"].get<double>());

  const auto text = topomorph("evaluate " + quoted(tmp / "pred") + " --method baseline --collection " + quoted(tmp / "bench"));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  for (const char* word : {"chair", "table", "mean", "fine P", "baseline"})
    EXPECT_NE(text.out.find(word), std::string::npos) << word;
}

TEST(EvaluateCli, BadInputsFollowSysexits) {
  const TempDir tmp;
  write_collection(tmp / "bench");
  ASSERT_EQ(topomorph("correspond --method baseline --collection " + quoted(tmp / "bench") + " --out " + quoted(tmp / "pred"))
                .exit_code,
            0);
  const std::string evaluate = "evaluate " + quoted(tmp / "pred") + " --collection " + quoted(tmp / "bench");
  const auto file = tmp / "pred" / "chair" / "chair_a__chair_b.json";

  // Unknown part id → 65 naming the file and the member.
  write_text(file, R"({"source": "chair_a", "target": "chair_b", "method": "baseline", "energy": 0.1,
    "pairs": [["seat", "no_such_part"]], "unmatched_source": [], "unmatched_target": [], "seconds": 0})");
  auto r = topomorph(evaluate);
  EXPECT_EQ(r.exit_code, 65);
  EXPECT_NE(r.err.find("chair_a__chair_b.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pairs[0][1]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no_such_part"), std::string::npos) << r.err;

  // Malformed JSON, and a member of the wrong type → 65.
  write_text(file, "{\"source\": ");
  r = topomorph(evaluate);
  EXPECT_EQ(r.exit_code, 65);
  EXPECT_NE(r.err.find("chair_a__chair_b.json"), std::string::npos) << r.err;
  write_text(file, R"({"source": "chair_a", "target": "chair_b", "method": "baseline", "energy": "low", "pairs": [],
    "unmatched_source": [], "unmatched_target": []})");
  r = topomorph(evaluate);
  EXPECT_EQ(r.exit_code, 65);
  EXPECT_NE(r.err.find("energy"), std::string::npos) << r.err;

  // A prediction that is missing → 66 naming it; a missing collection → 66.
  std::filesystem::remove(file);
  r = topomorph(evaluate);
  EXPECT_EQ(r.exit_code, 66);
  EXPECT_NE(r.err.find("chair_a__chair_b.json"), std::string::npos) << r.err;
  EXPECT_EQ(topomorph("evaluate --method baseline --collection " + quoted(tmp / "absent")).exit_code, 66);
  EXPECT_EQ(topomorph("correspond --method baseline " + sample() + " " + quoted(tmp / "absent.xml")).exit_code, 66);

  // A labels file naming an unknown part → 65; a missing labels file → 66.
  write_text(tmp / "bench" / "table" / "table_a.labels",
             R"({"format": "topomorph-labels", "version": 1, "labels": {"zz": "top"}})");
  EXPECT_EQ(topomorph("evaluate --method baseline --collection " + quoted(tmp / "bench")).exit_code, 65);
  std::filesystem::remove(tmp / "bench" / "table" / "table_a.labels");
  EXPECT_EQ(topomorph("evaluate --method baseline --collection " + quoted(tmp / "bench")).exit_code, 66);

  // Usage.
  EXPECT_EQ(topomorph("correspond --method baseline " + sample()).exit_code, 64);
  EXPECT_EQ(topomorph("correspond --method baseline --collection " + quoted(tmp / "bench")).exit_code, 64);
  EXPECT_EQ(topomorph("correspond --method magic " + sample() + " " + sample()).exit_code, 64);
  EXPECT_EQ(topomorph("evaluate --collection " + quoted(tmp / "bench")).exit_code, 64);
  EXPECT_EQ(topomorph("evaluate --method baseline").exit_code, 64);
}

}  // namespace
}  // namespace topomorph
