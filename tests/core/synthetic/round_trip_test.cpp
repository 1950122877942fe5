// SPDX-License-Identifier: GPL-3.0-or-later
// `topomorph generate`, run as a user would: the files it writes read back (graph, meshes, labels)
// to exactly the shapes generated in process; it refuses to write over something else.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/synthetic/collection.h"
#include "storage/file_util.h"
#include "storage/labels_io.h"
#include "storage/shape_io.h"
#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

CommandResult topomorph(const std::string& args) { return run_command("'" + topomorph_binary().string() + "' " + args); }

TEST(GenerateCommand, WritesACollectionThatReadsBackExactly) {
  const TempDir tmp;
  const std::string out = (tmp / "bench").string();
  const auto r = topomorph("--json generate --category all --count 2 --seed 77 --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["shapes"], 10);
  ASSERT_EQ(report["categories"].size(), 5u);
  EXPECT_EQ(report["categories"][0]["category"], "chair");

  const auto manifest = nlohmann::json::parse(storage::read_file(tmp / "bench" / "collection.json"));
  EXPECT_EQ(manifest["format"], "topomorph-collection");
  EXPECT_EQ(manifest["version"], 1);
  EXPECT_EQ(manifest["seed"], 77);
  EXPECT_EQ(manifest["count"], 2);
  EXPECT_EQ(manifest["exact"], false);
  EXPECT_EQ(manifest["turns"], true);
  EXPECT_EQ(manifest["complete"], true);
  ASSERT_EQ(manifest["shapes"].size(), 10u);

  const auto expected =
      generate_collection({.categories = {kAllCategories.begin(), kAllCategories.end()}, .count = 2, .seed = 77, .shape = {}});
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const CollectionShape& want = expected[i];
    const auto& entry = manifest["shapes"][i];
    ASSERT_EQ(entry["name"], want.name);
    const auto file = tmp / "bench" / entry["file"].get<std::string>();
    EXPECT_EQ(file, tmp / "bench" / to_string(want.category) / (want.name + ".xml"));
    StructureGraph got = storage::read_shape(file);  // validates, loads every mesh
    const PartLabels labels = storage::read_labels(storage::labels_path_for(file), got);
    EXPECT_EQ(labels, want.shape.labels) << want.name;
    StructureGraph ref = want.shape.graph;
    for (PartId p : got.parts.ids()) {
      ASSERT_TRUE(got.parts[p].mesh.has_value());
      EXPECT_EQ(got.parts[p].mesh_path, "meshes/" + want.name + "/" + got.parts[p].name + ".obj");
      EXPECT_TRUE(std::filesystem::is_regular_file(file.parent_path() / got.parts[p].mesh_path));
      got.parts[p].surface_samples.clear();
      ref.parts[p].mesh_path = got.parts[p].mesh_path;
    }
    EXPECT_EQ(got, ref) << want.name;
  }
}

TEST(GenerateCommand, RerunIsAllowedOtherSpecsAndForeignFoldersAreRefused) {
  const TempDir tmp;
  const std::string out = "'" + (tmp / "c").string() + "'";
  ASSERT_EQ(topomorph("generate --category bed --count 1 --out " + out).exit_code, 0);
  const std::string before = storage::read_file(tmp / "c" / "bed" / "bed_000.xml");
  const auto again = topomorph("generate --category bed --count 1 --out " + out);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(storage::read_file(tmp / "c" / "bed" / "bed_000.xml"), before);
  EXPECT_NE(again.out.find("bed"), std::string::npos);

  const auto other = topomorph("generate --category bed --count 1 --seed 3 --out " + out);
  EXPECT_EQ(other.exit_code, 73);
  EXPECT_NE(other.err.find("different collection"), std::string::npos) << other.err;
  EXPECT_EQ(topomorph("generate --category bed --count 1 --seed 3 --force --out " + out).exit_code, 0);
  EXPECT_NE(storage::read_file(tmp / "c" / "bed" / "bed_000.xml"), before);

  write_text(tmp / "foreign" / "notes.txt", "mine");
  const auto foreign = topomorph("generate --category chair --count 1 --out '" + (tmp / "foreign").string() + "'");
  EXPECT_EQ(foreign.exit_code, 73);
  EXPECT_NE(foreign.err.find("not empty"), std::string::npos) << foreign.err;
  EXPECT_EQ(topomorph("generate --category sofa --count 1 --out '" + (tmp / "x").string() + "'").exit_code, 64);
}

TEST(GenerateCommand, ExactAndNoTurnsAreRecordedAndApplied) {
  const TempDir tmp;
  const auto r =
      topomorph("generate --category table --count 3 --exact --no-turns --seed 5 --out '" + (tmp / "t").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto manifest = nlohmann::json::parse(storage::read_file(tmp / "t" / "collection.json"));
  EXPECT_EQ(manifest["exact"], true);
  EXPECT_EQ(manifest["turns"], false);
  for (const auto& s : manifest["shapes"]) EXPECT_EQ(s["turned"], false);
  const StructureGraph g = storage::read_shape(tmp / "t" / "table" / "table_000.xml");
  const auto want = generate_shape(Category::Table, {.exact = true, .random_turns = false}, shape_seed(5, Category::Table, 0));
  for (PartId p : g.parts.ids()) EXPECT_EQ(g.parts[p].geometry, want.graph.parts[p].geometry);
  EXPECT_NE(r.out.find("exact"), std::string::npos);
  EXPECT_NE(r.out.find("parts min/med/max"), std::string::npos);
}

}  // namespace
}  // namespace topomorph
