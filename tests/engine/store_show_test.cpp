// SPDX-License-Identifier: GPL-3.0-or-later
// `topomorph store show RESULTS A B`: one stored pair read back through storage::StoreReader, as a
// user reads it — matches with kind, provenance and split, unmatched parts, energies, labels.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;
namespace fs = std::filesystem;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
CommandResult topomorph(const std::string& args) { return run_command(q(topomorph_binary()) + " " + args); }

/// Three generated chairs (labels beside them) and their all-pairs store.
class StoreShow : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(topomorph("--log-level warn generate --category chair --count 3 --out " + q(tmp_ / "chairs")).exit_code, 0);
    const auto run =
        topomorph("--log-level warn allpairs --collection " + q(tmp_ / "chairs") + " --out " + q(store()) + " --threads 1");
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  [[nodiscard]] fs::path store() const { return tmp_ / "store"; }
  TempDir tmp_;
};

TEST_F(StoreShow, JsonNamesEveryMatchWithKindProvenanceSplitAndLabels) {
  const auto r = topomorph("--json store show " + q(store()) + " chair_000 chair_001");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["source"], "chair_000");
  EXPECT_EQ(j["target"], "chair_001");
  ASSERT_TRUE(j["ok"].get<bool>());
  EXPECT_TRUE(j["labels"]["source"].get<bool>()) << j["labels"];
  ASSERT_FALSE(j["matches"].empty());
  const std::set<std::string> provenances = {"search", "coverage", "expansion", "given"};
  std::size_t search = 0;
  for (const auto& m : j["matches"]) {
    EXPECT_TRUE(provenances.count(m["provenance"].get<std::string>())) << m;
    if (m["provenance"] == "search") ++search;
    EXPECT_EQ(m["kind"], std::to_string(m["source"].size()) + "→" + std::to_string(m["target"].size())) << m;
    for (const auto& p : m["source"]) {
      EXPECT_EQ(p["part"].get<std::string>().rfind('p', 0), 0u) << p;  // generated ids p00, p01, ...
      EXPECT_FALSE(p["label"].get<std::string>().empty()) << p;
    }
    if (m["split"] == "cut") {
      for (const auto& p : (m["source"].size() > 1 ? m["source"] : m["target"])) {
        EXPECT_TRUE(p.contains("piece")) << m;
      }
    }
  }
  EXPECT_GT(search, 0u);
  // The pair's energy is the winning search's (the direction rule picks it), never a third value.
  const double e = j["energy"].get<double>();
  const double winner = j["winning_search"] == "source_to_target" ? j["energy_source_to_target"].get<double>()
                                                                  : j["energy_target_to_source"].get<double>();
  EXPECT_DOUBLE_EQ(e, winner) << j.dump();
  // Asked the other way round, the same pair is shown mirrored: sides and searches swap.
  const auto back = nlohmann::json::parse(topomorph("--json store show " + q(store()) + " chair_001 chair_000").out);
  EXPECT_EQ(back["energy_source_to_target"], j["energy_target_to_source"]);
  EXPECT_EQ(back["matches"].size(), j["matches"].size());
  EXPECT_EQ(back["matches"][0]["source"], j["matches"][0]["target"]);
  EXPECT_EQ(back["unmatched_source"], j["unmatched_target"]);
}

TEST_F(StoreShow, TextShowsLabelsAndSaysWhenThereAreNone) {
  const auto r = topomorph("store show " + q(store()) + " chair_000 chair_002");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("chair_000 → chair_002"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("provenance"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("search"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(seat"), std::string::npos) << r.out;  // "p00 (seat)" and the like
  EXPECT_NE(r.out.find("unmatched chair_000:"), std::string::npos) << r.out;
  // Without the .labels files the ids alone are shown, and the output says why.
  for (const auto& e : fs::recursive_directory_iterator(tmp_ / "chairs"))
    if (e.path().extension() == ".labels") fs::remove(e.path());
  const auto bare = topomorph("store show " + q(store()) + " chair_000 chair_002");
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  EXPECT_NE(bare.out.find("labels of chair_000: none"), std::string::npos) << bare.out;
  EXPECT_EQ(bare.out.find("(seat"), std::string::npos) << bare.out;
}

TEST_F(StoreShow, UnknownShapesAndThePairWithItselfAreErrors) {
  const auto unknown = topomorph("store show " + q(store()) + " chair_000 sofa_9");
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.err.find("sofa_9"), std::string::npos) << unknown.err;
  const auto same = topomorph("store show " + q(store()) + " chair_000 chair_000");
  EXPECT_EQ(same.exit_code, 65) << same.err;
  EXPECT_EQ(topomorph("store show " + q(store()) + " chair_000").exit_code, 64);
  EXPECT_EQ(topomorph("store show " + q(tmp_ / "absent") + " a b").exit_code, 66);
}

}  // namespace
}  // namespace topomorph
