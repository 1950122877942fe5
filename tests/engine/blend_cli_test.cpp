// SPDX-License-Identifier: GPL-3.0-or-later
// `topomorph blend`, `blend-at` and `blend-show` through the real binary on real files.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;
namespace fs = std::filesystem;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
CommandResult topomorph(const std::string& args) { return run_command(q(topomorph_binary()) + " " + args); }

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Two generated chairs: DIR/chair/chair_000.xml and chair_001.xml.
std::pair<fs::path, fs::path> two_chairs(const fs::path& dir) {
  const auto r = topomorph("--log-level warn generate --category chair --count 2 --out " + q(dir));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "chair"))
    if (e.path().extension() == ".xml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files.size(), 2u);
  return {files.at(0), files.at(1)};
}

TEST(BlendCli, RunsAreByteIdenticalOnOneAndTwoThreadsAndListTheirPaths) {
  const TempDir tmp;
  const auto [a, b] = two_chairs(tmp / "shapes");
  const std::string common = "--log-level warn --json blend " + q(a) + " " + q(b) + " --paths 5 --inbetweens 6 -k 3 --seed 4";
  const auto one = topomorph(common + " --threads 1 --out " + q(tmp / "one"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto two = topomorph(common + " --threads 2 --batch-paths 2 --out " + q(tmp / "two"));
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const std::string file = "blends.h5";
  EXPECT_FALSE(bytes_of(tmp / "one" / file).empty());
  EXPECT_EQ(bytes_of(tmp / "one" / file), bytes_of(tmp / "two" / file));
  const auto summary = nlohmann::json::parse(one.out);
  EXPECT_EQ(summary["paths"], 5);
  EXPECT_EQ(summary["ranking"].size(), 5u);
  EXPECT_LE(summary["distinct"].size(), 3u);
  // A finished run is refused without --resume; with it nothing is recomputed and nothing changes.
  const auto again = topomorph(common + " --threads 1 --out " + q(tmp / "one"));
  EXPECT_EQ(again.exit_code, 74) << again.err;
  EXPECT_NE(again.err.find("--resume"), std::string::npos) << again.err;
  const auto resumed = topomorph(common + " --threads 1 --resume --out " + q(tmp / "one"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(nlohmann::json::parse(resumed.out)["paths_done"], 0);
  EXPECT_EQ(bytes_of(tmp / "one" / file), bytes_of(tmp / "two" / file));

  // blend-show: the ranked paths, one path's in-betweens, one in-between's graph.
  const auto list = topomorph("--json blend-show " + q(tmp / "one"));
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const auto paths = nlohmann::json::parse(list.out)["paths"];
  ASSERT_EQ(paths.size(), 5u);
  const int best = paths[0]["path"];
  const auto ibs = topomorph("--json blend-show " + q(tmp / "one") + " --path " + std::to_string(best));
  ASSERT_EQ(ibs.exit_code, 0) << ibs.err;
  const auto inbetweens = nlohmann::json::parse(ibs.out)["inbetweens"];
  ASSERT_FALSE(inbetweens.empty());
  const int index = inbetweens[0]["index"];
  const auto graph = topomorph("blend-show " + q(tmp / "one") + " --path " + std::to_string(best) + " --index " +
                               std::to_string(index) + " --out " + q(tmp / "ib.json"));
  ASSERT_EQ(graph.exit_code, 0) << graph.err;
  EXPECT_EQ(topomorph("validate " + q(tmp / "ib.json")).exit_code, 0);
  // An in-between index that does not exist: a clear message and EX_DATAERR.
  const auto missing = topomorph("blend-show " + q(tmp / "one") + " --path 0 --index 4000");
  EXPECT_EQ(missing.exit_code, 65);
  EXPECT_NE(missing.err.find("no in-between 4000"), std::string::npos) << missing.err;
  const auto no_path = topomorph("blend-show " + q(tmp / "one") + " --path 9");
  EXPECT_EQ(no_path.exit_code, 65);
  EXPECT_NE(no_path.err.find("no path 9"), std::string::npos) << no_path.err;
}

TEST(BlendCli, BlendAtWritesGraphsWithTheirProvenance) {
  const TempDir tmp;
  const auto [a, b] = two_chairs(tmp / "shapes");
  for (const char* name : {"mid.json", "mid.xml"}) {
    const auto r = topomorph("--log-level warn blend-at " + q(a) + " " + q(b) + " --t 0.4 --out " + q(tmp / name));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(topomorph("validate " + q(tmp / name)).exit_code, 0) << name;
    std::ifstream in(tmp / (std::string(name) + ".blend.json"));
    const auto provenance = nlohmann::json::parse(in);
    EXPECT_EQ(provenance["t"], 0.4);
    EXPECT_EQ(provenance["correspondence"], "geotopo");
    EXPECT_EQ(provenance["source"], fs::absolute(a).string());
    EXPECT_TRUE(provenance["parts"].empty());
  }
  // t = 0 is the source.
  const auto zero = topomorph("--json --log-level warn blend-at " + q(a) + " " + q(b) + " --t 0 --out " + q(tmp / "zero.json"));
  ASSERT_EQ(zero.exit_code, 0) << zero.err;
  EXPECT_TRUE(nlohmann::json::parse(zero.out)["plausible"].get<bool>());
}

TEST(BlendCli, BadInputGetsAClearMessageAndASysexitsCode) {
  const TempDir tmp;
  const auto [a, b] = two_chairs(tmp / "shapes");
  // t outside [0, 1]: a usage error naming the flag.
  const auto t = topomorph("blend-at " + q(a) + " " + q(b) + " --t 1.5 --out " + q(tmp / "x.json"));
  EXPECT_EQ(t.exit_code, 64);
  EXPECT_NE((t.err + t.out).find("--t"), std::string::npos) << t.err;
  // A correspondence naming a part the source lacks: EX_DATAERR naming the part.
  write_text(tmp / "bad.json", "{\"source\": \"" + a.stem().string() + "\", \"target\": \"" + b.stem().string() +
                                   "\", \"method\": \"given\", \"energy\": 0, \"pairs\": [[\"no_such_part\", \"p00\"]], "
                                   "\"unmatched_source\": [], \"unmatched_target\": [], \"seconds\": 0}\n");
  const auto bad =
      topomorph("blend " + q(a) + " " + q(b) + " --correspondence " + q(tmp / "bad.json") + " --out " + q(tmp / "bad.blend"));
  EXPECT_EQ(bad.exit_code, 65) << bad.err;
  EXPECT_NE(bad.err.find("no_such_part"), std::string::npos) << bad.err;
  const auto parts = topomorph("blend-at " + q(a) + " " + q(b) + " --parts nothing_here --out " + q(tmp / "p.json"));
  EXPECT_EQ(parts.exit_code, 65);
  EXPECT_NE(parts.err.find("nothing_here"), std::string::npos) << parts.err;
  const auto ext = topomorph("blend-at " + q(a) + " " + q(b) + " --out " + q(tmp / "p.obj"));
  EXPECT_EQ(ext.exit_code, 65);
  EXPECT_NE(ext.err.find(".xml"), std::string::npos) << ext.err;
}

TEST(BlendCli, TheAuthorsChairPairBlendsWithItsCorrespondenceFile) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const TempDir tmp;
  const auto r = topomorph("--json --log-level warn blend-at " + q(dir / "Source" / "SimpleChair1.xml") + " " +
                           q(dir / "Target" / "shortChair01.xml") + " --t 0.5 --correspondence " + q(dir / "correspondence.txt") +
                           " --out " + q(tmp / "mid.xml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(topomorph("validate " + q(tmp / "mid.xml")).exit_code, 0);
  const auto run = topomorph("--json --log-level warn blend " + q(dir / "Source" / "SimpleChair1.xml") + " " +
                             q(dir / "Target" / "shortChair01.xml") + " --correspondence " + q(dir / "correspondence.txt") +
                             " --paths 3 --inbetweens 5 --threads 1 --out " + q(tmp / "chairs"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["paths_done"], 3);
}

}  // namespace
}  // namespace topomorph
