// SPDX-License-Identifier: GPL-3.0-or-later
// The GeoTopo flags, the geotopo-nosym column and the parameter record of result stores, through
// the real binary on real files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;
namespace fs = std::filesystem;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
CommandResult topomorph(const std::string& args) { return run_command(q(topomorph_binary()) + " " + args); }

/// A labelled collection of three generated chairs (six ordered pairs, three unordered).
void generate_chairs(const fs::path& dir) {
  const auto r = topomorph("--log-level warn generate --category chair --count 3 --out " + q(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

nlohmann::json correspond_pair(const fs::path& pair_dir, const std::string& flags) {
  const auto r = topomorph("--json correspond " + flags + " " + q(pair_dir / "Source" / "SimpleChair1.xml") + " " +
                           q(pair_dir / "Target" / "shortChair01.xml"));
  EXPECT_EQ(r.exit_code, 0) << flags << ": " << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(GeoTopoCli, FlagsChangeTheChairPairsCorrespondence) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const auto plain = correspond_pair(dir, "");
  const auto one_direction = correspond_pair(dir, "--one-direction");
  const auto no_symmetry = correspond_pair(dir, "--no-symmetry");
  // The backward search wins by default; without it the forward one has to do.
  EXPECT_EQ(plain["direction"], "backward");
  EXPECT_EQ(one_direction["direction"], "forward");
  EXPECT_NE(plain["energy"], one_direction["energy"]);
  EXPECT_EQ(one_direction["energy"], plain["energy_forward"]);
  EXPECT_NE(plain["energy"], no_symmetry["energy"]);
  // Flags that keep the defaults change nothing.
  const auto explicit_defaults = correspond_pair(dir, "--beam-local 4 --beam-global 20");
  EXPECT_EQ(explicit_defaults["energy"], plain["energy"]);
  EXPECT_EQ(explicit_defaults["pairs"], plain["pairs"]);
}

TEST(GeoTopoCli, OutOfRangeValuesAreUsageErrorsNamingTheFlag) {
  for (const char* args : {"--beam-local 0", "--beam-global 0", "--samples 1", "--cover-distance -0.5", "--coarse x"}) {
    const auto r = topomorph(std::string("correspond ") + args + " a.xml b.xml");
    EXPECT_EQ(r.exit_code, 64) << args;
    const std::string flag = std::string(args).substr(0, std::string(args).find(' '));
    EXPECT_NE(r.err.find(flag), std::string::npos) << args << ": " << r.err;
  }
  // Every command that runs the matcher takes the group.
  for (const char* command : {"correspond", "evaluate", "allpairs", "bench correspond", "bench allpairs"}) {
    const auto help = topomorph(std::string(command) + " --help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_NE(help.out.find("GeoTopo"), std::string::npos) << command;
    EXPECT_NE(help.out.find("--cover-distance"), std::string::npos) << command;
    EXPECT_NE(help.out.find("--full-energy"), std::string::npos) << command;  // bench correspond: its own
  }
}

TEST(GeoTopoCli, EvaluatePrintsTheNoSymmetryColumn) {
  const TempDir tmp;
  generate_chairs(tmp / "chairs");
  const auto text = topomorph("--log-level warn evaluate --collection " + q(tmp / "chairs") +
                              " --method geotopo --method geotopo-nosym --threads 1");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("geotopo-nosym"), std::string::npos) << text.out;
  const auto json = topomorph("--json --log-level warn evaluate --collection " + q(tmp / "chairs") +
                              " --method geotopo --method geotopo-nosym --threads 1");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto doc = nlohmann::json::parse(json.out);
  ASSERT_EQ(doc["methods"].size(), 2u);
  EXPECT_EQ(doc["methods"][0]["method"], "geotopo");
  EXPECT_EQ(doc["methods"][1]["method"], "geotopo-nosym");
  EXPECT_EQ(doc["methods"][1]["from"], "computed");
  EXPECT_EQ(doc["methods"][1]["mean"]["pairs"], 6);
  // The variant is GeoTopo with --no-symmetry: the same scores as that flag on the plain method.
  const auto flag = topomorph("--json --log-level warn evaluate --collection " + q(tmp / "chairs") +
                              " --method geotopo --no-symmetry --threads 1");
  ASSERT_EQ(flag.exit_code, 0) << flag.err;
  EXPECT_EQ(nlohmann::json::parse(flag.out)["methods"][0]["mean"], doc["methods"][1]["mean"]);
}

TEST(GeoTopoCli, ResumeWithOtherParametersIsRefusedAndTheStoreKept) {
  const TempDir tmp;
  generate_chairs(tmp / "chairs");
  const std::string run =
      "--log-level warn allpairs --collection " + q(tmp / "chairs") + " --out " + q(tmp / "store") + " --threads 1 ";
  const auto first = topomorph(run + "--limit-pairs 2 --cover-distance 0.03");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto manifest = nlohmann::json::parse(run_command("cat " + q(tmp / "store" / "manifest.json")).out);
  ASSERT_TRUE(manifest.contains("parameters"));
  const auto& lines = manifest["parameters"];
  EXPECT_NE(std::find(lines.begin(), lines.end(), "geotopo.reporting.cover_distance=0.03"), lines.end()) << lines.dump();

  const auto refused = topomorph(run + "--resume --cover-distance 0.02");
  EXPECT_EQ(refused.exit_code, 74) << refused.err;  // as the method and seed refusals (StoreError)
  EXPECT_NE(refused.err.find("geotopo.reporting.cover_distance=0.03, this run has 0.02"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find((tmp / "store").string()), std::string::npos) << refused.err;

  const auto check = topomorph("--json store check " + q(tmp / "store"));
  ASSERT_EQ(check.exit_code, 0) << check.out;
  EXPECT_EQ(nlohmann::json::parse(check.out)["pairs_checked"], 2);
  const auto info = topomorph("--json store info " + q(tmp / "store"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["pairs_committed"], 2);
  EXPECT_EQ(nlohmann::json::parse(info.out)["parameters"], lines);

  // Nor does the default (another value) pass; with the store's own parameters the run finishes.
  EXPECT_EQ(topomorph(run + "--resume").exit_code, 74);
  const auto resumed = topomorph(run + "--resume --cover-distance 0.03");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(nlohmann::json::parse(topomorph("--json store info " + q(tmp / "store")).out)["pairs_committed"], 3);
}

}  // namespace
}  // namespace topomorph
