// SPDX-License-Identifier: GPL-3.0-or-later
// `topomorph render` run as a user would: pictures written, deterministic bytes, clear errors with
// sysexits codes on bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "storage/cairo_canvas.h"
#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

CommandResult topomorph(const std::string& args) { return run_command("'" + topomorph_binary().string() + "' " + args); }

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

std::string sample() { return quoted(source_dir() / "deploy" / "samples" / "bar_stool.json"); }

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double foreground_share(const storage::RgbImage& image) {
  std::size_t count = 0;
  for (std::size_t k = 0; k + 2 < image.rgb.size(); k += 3)
    count += (image.rgb[k] > 250 && image.rgb[k + 1] > 250 && image.rgb[k + 2] > 250) ? 0 : 1;
  return static_cast<double>(count) / (static_cast<double>(image.width) * image.height);
}

TEST(RenderCli, ShapeToPngSvgAndPdfWithTheSameBytesTwice) {
  const TempDir tmp;
  for (const char* ext : {"png", "svg", "pdf"}) {
    const auto out = tmp / (std::string("stool.") + ext);
    const auto r = topomorph("render " + sample() + " --labels --view front --size 300 200 --out " + quoted(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("300 × 200"), std::string::npos) << r.out;
    ASSERT_TRUE(std::filesystem::exists(out)) << ext;
  }
  const auto again = tmp / "again.png";
  ASSERT_EQ(topomorph("render " + sample() + " --labels --view front --size 300 200 --out " + quoted(again)).exit_code, 0);
  EXPECT_EQ(read_bytes(tmp / "stool.png"), read_bytes(again));
  const auto again_svg = tmp / "again.svg";
  ASSERT_EQ(topomorph("render " + sample() + " --labels --view front --size 300 200 --out " + quoted(again_svg)).exit_code, 0);
  EXPECT_EQ(read_bytes(tmp / "stool.svg"), read_bytes(again_svg));
  const auto image = storage::decode_png(read_bytes(tmp / "stool.png"), "stool.png");
  EXPECT_EQ(image.width, 300);
  EXPECT_EQ(image.height, 200);
  EXPECT_GT(foreground_share(image), 0.05);
}

TEST(RenderCli, BadInputGetsAClearMessageAndASysexitsCode) {
  const TempDir tmp;
  const auto missing = topomorph("render " + quoted(tmp / "nope.json") + " --out " + quoted(tmp / "x.png"));
  EXPECT_EQ(missing.exit_code, 66) << missing.err;
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos) << missing.err;
  const auto extension = topomorph("render " + sample() + " --out " + quoted(tmp / "x.jpg"));
  EXPECT_EQ(extension.exit_code, 64);
  EXPECT_NE(extension.err.find("x.jpg"), std::string::npos) << extension.err;
  EXPECT_EQ(topomorph("render " + sample()).exit_code, 64);  // no --out
  const auto no_store = topomorph("render heatmap " + quoted(tmp / "nostore") + " --out " + quoted(tmp / "h.png"));
  EXPECT_EQ(no_store.exit_code, 66) << no_store.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.png"));
  EXPECT_FALSE(std::filesystem::exists(tmp / "h.png"));
}

TEST(RenderCli, CorrespondenceFromAFileAndComputed) {
  const TempDir tmp;
  const std::string stool = sample();
  // A correspondence JSON naming an unknown part is refused, naming it.
  write_text(tmp / "bad.json", R"({"source": "bar_stool", "target": "bar_stool", "method": "baseline", "energy": 0.5,
    "pairs": [["no_such_part", "seat"]], "unmatched_source": [], "unmatched_target": [], "seconds": 0})");
  const auto bad = topomorph("render correspondence " + stool + " " + stool + " --from " + quoted(tmp / "bad.json") + " --out " +
                             quoted(tmp / "bad.png"));
  EXPECT_EQ(bad.exit_code, 65) << bad.err;
  EXPECT_NE(bad.err.find("no_such_part"), std::string::npos) << bad.err;

  const auto computed = topomorph("--json render correspondence " + stool + " " + stool + " --out " + quoted(tmp / "pair.png"));
  ASSERT_EQ(computed.exit_code, 0) << computed.err;
  const auto doc = nlohmann::json::parse(computed.out);
  EXPECT_GT(doc["matches"].get<int>(), 0);
  EXPECT_NE(doc["caption"][0].get<std::string>().find("GeoTopo energy"), std::string::npos);
  const auto image = storage::decode_png(read_bytes(tmp / "pair.png"), "pair.png");
  EXPECT_EQ(image.width, 1400);
  EXPECT_GT(foreground_share(image), 0.03);

  // The prediction `correspond --json` prints renders from the file too.
  const auto predicted = topomorph("--json correspond --method baseline " + stool + " " + stool);
  ASSERT_EQ(predicted.exit_code, 0) << predicted.err;
  write_text(tmp / "pred.json", predicted.out);
  const auto from_file = topomorph("render correspondence " + stool + " " + stool + " --from " + quoted(tmp / "pred.json") +
                                   " --out " + quoted(tmp / "pred.svg"));
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  EXPECT_NE(from_file.out.find("baseline correspondence"), std::string::npos) << from_file.out;
}

TEST(RenderCli, HeatmapOfAStoreOrderedByCategory) {
  const TempDir tmp;
  for (const char* category : {"chair", "table"}) {
    const auto g =
        topomorph(std::string("generate --category ") + category + " --count 3 --out " + quoted(tmp / "gen" / category));
    ASSERT_EQ(g.exit_code, 0) << g.err;
  }
  const auto run =
      topomorph("allpairs --method baseline --collection " + quoted(tmp / "gen") + " --out " + quoted(tmp / "store"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto r = topomorph("render heatmap " + quoted(tmp / "store") + " --size 600 500 --out " + quoted(tmp / "heat.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ordered by category"), std::string::npos) << r.out;
  const auto image = storage::decode_png(read_bytes(tmp / "heat.png"), "heat.png");
  EXPECT_EQ(image.width, 600);
  EXPECT_GT(foreground_share(image), 0.2);

  // Thumbnails of every store shape: the same bytes at 1 and 2 threads.
  for (const char* threads : {"1", "2"}) {
    const auto t = topomorph(std::string("render thumbnails ") + quoted(tmp / "store") + " --size 96 96 --quiet --threads " +
                             threads + " --out " + quoted(tmp / (std::string("thumbs") + threads)));
    ASSERT_EQ(t.exit_code, 0) << t.err;
    EXPECT_NE(t.out.find("wrote 6 thumbnails"), std::string::npos) << t.out;
  }
  for (const char* name : {"chair_000.png", "chair_002.png", "table_001.png"}) {
    const std::string one = read_bytes(tmp / "thumbs1" / name);
    EXPECT_EQ(one, read_bytes(tmp / "thumbs2" / name)) << name;
    EXPECT_GT(foreground_share(storage::decode_png(one, name)), 0.05) << name;
  }
}

/// Two categories of three generated shapes, all pairs (baseline), optionally analysed.
std::filesystem::path small_store(const TempDir& tmp, bool analyse) {
  for (const char* category : {"chair", "table"}) {
    const auto g =
        topomorph(std::string("generate --category ") + category + " --count 3 --seed 7 --out " + quoted(tmp / "gen" / category));
    EXPECT_EQ(g.exit_code, 0) << g.err;
  }
  const auto run =
      topomorph("allpairs --method baseline --threads 1 --collection " + quoted(tmp / "gen") + " --out " + quoted(tmp / "store"));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  if (analyse) {
    const auto a = topomorph("analyze " + quoted(tmp / "store"));
    EXPECT_EQ(a.exit_code, 0) << a.err;
  }
  return tmp / "store";
}

TEST(RenderCli, BlendStripOfAPathAndOfTheDistinctOnesFromARunOrAStore) {
  const TempDir tmp;
  const auto chairs = tmp / "gen" / "chair" / "chair";
  ASSERT_EQ(topomorph("generate --category chair --count 2 --seed 7 --out " + quoted(tmp / "gen" / "chair")).exit_code, 0);
  const auto store_runs = tmp / "store" / "blends" / "run-a";
  const auto blend = topomorph("blend " + quoted(chairs / "chair_000.xml") + " " + quoted(chairs / "chair_001.xml") +
                               " --paths 2 --inbetweens 4 --seed 3 --threads 1 --out " + quoted(store_runs));
  ASSERT_EQ(blend.exit_code, 0) << blend.err;

  const auto path = topomorph("--json render blend " + quoted(store_runs) + " --pair chair_000 chair_001 --path 1 --out " +
                              quoted(tmp / "strip.png"));
  ASSERT_EQ(path.exit_code, 0) << path.err;
  const auto doc = nlohmann::json::parse(path.out);
  EXPECT_EQ(doc["path"], 1);
  EXPECT_EQ(doc["kept"].get<int>() + doc["rejected"].get<int>(), 4);
  const auto image = storage::decode_png(read_bytes(tmp / "strip.png"), "strip.png");
  EXPECT_EQ(image.width, 6 * 220);  // source, 4 samples, target in one row
  EXPECT_GT(foreground_share(image), 0.03);

  // The same run found from the store folder holding it; the distinct ones; same bytes twice.
  const auto distinct = topomorph("render blend " + quoted(tmp / "store") + " --pair chair_000 chair_001 --distinct --out " +
                                  quoted(tmp / "distinct.svg"));
  ASSERT_EQ(distinct.exit_code, 0) << distinct.err;
  EXPECT_NE(read_bytes(tmp / "distinct.svg").find("<svg"), std::string::npos);
  ASSERT_EQ(topomorph("render blend " + quoted(tmp / "store") + " --run run-a --pair chair_000 chair_001 --path 1 --out " +
                      quoted(tmp / "again.png"))
                .exit_code,
            0);
  EXPECT_EQ(read_bytes(tmp / "strip.png"), read_bytes(tmp / "again.png"));

  // Bad input: another pair (named in the message), an unknown path, a folder without runs.
  const auto other =
      topomorph("render blend " + quoted(store_runs) + " --pair chair_000 table_000 --out " + quoted(tmp / "x.png"));
  EXPECT_EQ(other.exit_code, 65) << other.err;
  EXPECT_NE(other.err.find("chair_000 -> table_000"), std::string::npos) << other.err;  // what was asked
  EXPECT_NE(other.err.find("chair_001"), std::string::npos) << other.err;               // what the run holds
  const auto no_path =
      topomorph("render blend " + quoted(store_runs) + " --pair chair_000 chair_001 --path 9 --out " + quoted(tmp / "x.png"));
  EXPECT_EQ(no_path.exit_code, 65) << no_path.err;
  EXPECT_NE(no_path.err.find("no path 9"), std::string::npos) << no_path.err;
  const auto none =
      topomorph("render blend " + quoted(tmp / "gen") + " --pair chair_000 chair_001 --out " + quoted(tmp / "x.png"));
  EXPECT_EQ(none.exit_code, 66) << none.err;
  EXPECT_NE(none.err.find("no blend runs"), std::string::npos) << none.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.png"));
}

TEST(RenderCli, MapOfAnAnalysedStoreAndAClearErrorWithoutAnalysis) {
  const TempDir tmp;
  const auto store = small_store(tmp, false);
  const auto before = topomorph("render map " + quoted(store) + " --out " + quoted(tmp / "map.png"));
  EXPECT_EQ(before.exit_code, 66) << before.err;
  EXPECT_NE(before.err.find("topomorph analyze"), std::string::npos) << before.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "map.png"));
  ASSERT_EQ(topomorph("analyze " + quoted(store)).exit_code, 0);
  const auto r = topomorph("render map " + quoted(store) + " --size 700 600 --out " + quoted(tmp / "map.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto image = storage::decode_png(read_bytes(tmp / "map.png"), "map.png");
  EXPECT_EQ(image.width, 700);
  EXPECT_GT(foreground_share(image), 0.05);
  ASSERT_EQ(topomorph("render map " + quoted(store) + " --size 700 600 --out " + quoted(tmp / "map.svg")).exit_code, 0);
  EXPECT_NE(read_bytes(tmp / "map.svg").find("<svg"), std::string::npos);
}

TEST(RenderCli, ReportIsAFolderOfOnePageAndItsPicturesTheSameAtAnyThreadCount) {
  const TempDir tmp;
  const auto store = small_store(tmp, true);
  for (const char* threads : {"1", "2"}) {
    const auto r = topomorph(std::string("report ") + quoted(store) + " --quiet --threads " + threads + " --out " +
                             quoted(tmp / (std::string("report") + threads)));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("index.html"), std::string::npos) << r.out;
  }
  const std::string html = read_bytes(tmp / "report1" / "index.html");
  EXPECT_EQ(html, read_bytes(tmp / "report2" / "index.html"));
  for (const char* wanted : {"Run summary", "Per-category retrieval", "heatmap.png", "Nearest neighbours", "Correspondences",
                             "pairs/", "No blend runs", "map.png", "style.css"})
    EXPECT_NE(html.find(wanted), std::string::npos) << wanted;
  EXPECT_EQ(html.find("http"), std::string::npos);
  for (const char* file : {"heatmap.png", "map.png", "style.css"})
    EXPECT_EQ(read_bytes(tmp / "report1" / file), read_bytes(tmp / "report2" / file)) << file;

  // Chosen pairs; an unknown name is refused naming it.
  const auto chosen = topomorph("report " + quoted(store) + " --quiet --pairs chair_000:table_001 --out " + quoted(tmp / "r3"));
  ASSERT_EQ(chosen.exit_code, 0) << chosen.err;
  EXPECT_NE(read_bytes(tmp / "r3" / "index.html").find("chair_000 → table_001"), std::string::npos);
  const auto unknown = topomorph("report " + quoted(store) + " --quiet --pairs chair_000:sofa_9 --out " + quoted(tmp / "r4"));
  EXPECT_EQ(unknown.exit_code, 65) << unknown.err;
  EXPECT_NE(unknown.err.find("sofa_9"), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace topomorph
