// SPDX-License-Identifier: GPL-3.0-or-later
// storage/correspondence_json.h: the prediction document round trip and its errors.
#include "storage/correspondence_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using storage::CorrespondenceDocument;

CorrespondenceDocument sample_document() {
  CorrespondenceDocument d;
  d.source = "simple_chair";
  d.target = "simple_table";
  d.method = "geotopo";
  d.energy = 0.125;
  d.pairs = {{"seat", "top"}, {"leg_fl", "leg_a"}};
  d.unmatched_source = {"back", "post_l"};
  d.seconds = 0.5;
  d.extra = {{"energy_forward", "0.25"}, {"terms", R"({"deformation":0.1,"split":[1,2]})"}};
  return d;
}

std::string error_of(std::string_view text) {
  try {
    (void)storage::parse_correspondence_json(text, "p.json");
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

TEST(CorrespondenceJson, RoundTripKeepsContractOrderAndExtras) {
  const CorrespondenceDocument d = sample_document();
  const std::string text = storage::format_correspondence_json(d);
  EXPECT_EQ(storage::parse_correspondence_json(text, "x"), d);
  const auto doc = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (const auto& [k, v] : doc.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"source", "target", "method", "energy", "pairs", "unmatched_source",
                                            "unmatched_target", "seconds", "energy_forward", "terms"}));
  EXPECT_NE(text.find(R"(["seat", "top"])"), std::string::npos) << text;  // one pair per line
}

TEST(CorrespondenceJson, FailedPairDocument) {
  CorrespondenceDocument d;
  d.source = "a";
  d.target = "b";
  d.method = "geotopo";
  d.error = "task 3 ('a' → 'b'): [something] failed";
  const std::string text = storage::format_correspondence_json(d);
  EXPECT_EQ(text.find("pairs"), std::string::npos);
  EXPECT_EQ(storage::parse_correspondence_json(text, "x").error, d.error);
  EXPECT_THROW((void)storage::format_correspondence_json({.source = "a",
                                                          .target = "b",
                                                          .method = "m",
                                                          .energy = 0,
                                                          .pairs = {},
                                                          .unmatched_source = {},
                                                          .unmatched_target = {},
                                                          .seconds = 0,
                                                          .error = {},
                                                          .extra = {{"pairs", "[]"}}}),
               InvalidInput);
}

TEST(CorrespondenceJson, ParseErrorsNameFileAndMember) {
  EXPECT_NE(error_of("{").find("p.json: not valid JSON"), std::string::npos);
  EXPECT_NE(error_of("[]").find("p.json: $"), std::string::npos);
  EXPECT_NE(error_of(R"({"target": "b", "method": "m"})").find("source: missing"), std::string::npos);
  const std::string base =
      R"({"source": "a", "target": "b", "method": "m", "energy": 0.1, "unmatched_source": [], "unmatched_target": [], )";
  EXPECT_NE(error_of(base + R"("pairs": [["x"]]})").find("pairs[0]: expected [source part, target part]"), std::string::npos);
  EXPECT_NE(error_of(base + R"("pairs": [["x", 3]]})").find("pairs[0][1]: expected a string"), std::string::npos);
  EXPECT_NE(error_of(R"({"source": "a", "target": "b", "method": "m", "energy": null, "pairs": []})").find("energy"),
            std::string::npos);
}

TEST(CorrespondenceJson, ResolvePairsChecksShapesAndParts) {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  CorrespondenceDocument d = sample_document();
  const auto pairs = storage::resolve_pairs(d, chair, table, "p.json");
  EXPECT_EQ(pairs, (std::vector<PartPair>{{chair.part_id("seat"), table.part_id("top")},
                                          {chair.part_id("leg_fl"), table.part_id("leg_a")}}));
  const auto message = [&](const CorrespondenceDocument& doc) {
    try {
      (void)storage::resolve_pairs(doc, chair, table, "p.json");
    } catch (const FormatError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CorrespondenceDocument bad = d;
  bad.pairs[1].second = "leg_z";
  EXPECT_NE(message(bad).find("p.json: pairs[1][1]: names unknown part 'leg_z' of shape 'simple_table'"), std::string::npos);
  bad = d;
  bad.unmatched_source.push_back("ghost");
  EXPECT_NE(message(bad).find("unmatched_source[2]"), std::string::npos);
  bad = d;
  bad.target = "other";
  EXPECT_NE(message(bad).find("target: is 'other'"), std::string::npos);
}

}  // namespace
}  // namespace topomorph
