// SPDX-License-Identifier: GPL-3.0-or-later
// storage/allpairs_store.h: the manifest's "parameters" record, and resumes that are refused when it
// differs (the store left byte for byte as it was).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "core/common/errors.h"
#include "storage/allpairs_store.h"
#include "storage/file_util.h"
#include "storage/native_graph.h"
#include "storage/store_check.h"
#include "storage/store_info.h"
#include "storage/store_reader.h"
#include "tests/support/store_fixtures.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::storage;
using topomorph::testing::TempDir;
namespace fs = std::filesystem;

constexpr const char* kParameters =
    "geotopo.cover_distance=0.04\n"
    "geotopo.search.local_width=4\n"
    "method=geotopo\n"
    "seed=7\n";

AllPairsManifest manifest(const std::string& parameters = kParameters) {
  return topomorph::testing::small_manifest(3, "geotopo", 7, parameters);
}

PairRecord ok_pair(std::uint32_t i, std::uint32_t j) {
  PairRecord r;
  r.source = i;
  r.target = j;
  r.ok = true;
  r.energy = r.energy_forward = r.energy_backward = 0.25;
  r.deformation = r.connectivity = r.split = 0.1;
  r.part_pairs.push_back({0, 0, 0, static_cast<std::uint8_t>(schema::MatchKind::OneToOne)});
  return r;
}

/// Every file of a store folder with its bytes, to show a refused resume changed nothing.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = read_file(e.path());
  return out;
}

/// A store of `m` with one committed pair.
void make_store(const fs::path& dir, const AllPairsManifest& m) {
  auto store = AllPairsStore::open(dir, m, false);
  store.commit_records({ok_pair(0, 1)});
}

std::string refusal(const fs::path& dir, const AllPairsManifest& m) {
  try {
    (void)AllPairsStore::open(dir, m, true);
  } catch (const StoreError& e) {
    return e.what();
  }
  return "(not refused)";
}

TEST(ResultStoreParameters, ManifestRecordsTheLinesAndResumeKeepsThem) {
  const TempDir tmp;
  const fs::path dir = tmp / "store";
  make_store(dir, manifest());
  const auto j = nlohmann::json::parse(read_file(dir / schema::kManifestFile));
  ASSERT_TRUE(j.contains("parameters"));
  EXPECT_EQ(j["parameters"],
            nlohmann::json({"geotopo.cover_distance=0.04", "geotopo.search.local_width=4", "method=geotopo", "seed=7"}));
  EXPECT_EQ(read_store_info(dir).manifest.parameters, kParameters);
  auto resumed = AllPairsStore::open(dir, manifest(), true);
  EXPECT_EQ(resumed.committed_count(), 1u);
  EXPECT_EQ(resumed.manifest().parameters, kParameters);
  resumed.commit_records({ok_pair(0, 2), ok_pair(1, 2)});
  resumed.consolidate({});
  EXPECT_TRUE(check_store(dir).problems.empty());
}

TEST(ResultStoreParameters, OtherValueIsRefusedNamingTheFirstDifferingKeyAndBothValues) {
  const TempDir tmp;
  const fs::path dir = tmp / "store";
  make_store(dir, manifest());
  const auto before = snapshot(dir);
  // Two keys differ; the first in key order is named.
  const std::string why = refusal(dir, manifest("geotopo.cover_distance=0.02\n"
                                                "geotopo.search.local_width=5\n"
                                                "method=geotopo\n"
                                                "seed=7\n"));
  EXPECT_NE(why.find("store " + dir.string() + " was made with geotopo.cover_distance=0.04, this run has 0.02"),
            std::string::npos)
      << why;
  EXPECT_EQ(why.find("local_width"), std::string::npos) << why;
  EXPECT_EQ(snapshot(dir), before);
  EXPECT_EQ(read_store_info(dir).pairs_committed, 1u);
  // Without --resume the parameter mismatch is what is reported, not "already holds this run".
  try {
    (void)AllPairsStore::open(
        dir, manifest("geotopo.cover_distance=0.04\ngeotopo.search.local_width=5\nmethod=geotopo\nseed=7\n"), false);
    FAIL() << "not refused";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("geotopo.search.local_width=4, this run has 5"), std::string::npos) << e.what();
  }
  EXPECT_EQ(snapshot(dir), before);
}

TEST(ResultStoreParameters, MissingOrExtraKeyIsRefused) {
  const TempDir tmp;
  const fs::path dir = tmp / "store";
  make_store(dir, manifest());
  const std::string extra = refusal(dir, manifest(std::string(kParameters) + "zeta=1\n"));
  EXPECT_NE(extra.find("was made without zeta, this run has zeta=1"), std::string::npos) << extra;
  const std::string missing = refusal(dir, manifest("geotopo.cover_distance=0.04\nmethod=geotopo\nseed=7\n"));
  EXPECT_NE(missing.find("was made with geotopo.search.local_width=4, this run does not have"), std::string::npos) << missing;
}

TEST(ResultStoreParameters, EmptyParameterRecordIsNotMixedWithAFullOne) {
  const TempDir tmp;
  const fs::path dir = tmp / "bare";
  make_store(dir, manifest(""));
  const auto j = nlohmann::json::parse(read_file(dir / schema::kManifestFile));
  EXPECT_EQ(j["parameters"], nlohmann::json::array());
  const auto before = snapshot(dir);
  const std::string why = refusal(dir, manifest());
  EXPECT_NE(why.find("records no parameters but this run has some"), std::string::npos) << why;
  EXPECT_NE(why.find(dir.string()), std::string::npos) << why;
  EXPECT_EQ(snapshot(dir), before);
  EXPECT_EQ(AllPairsStore::open(dir, manifest(""), true).committed_count(), 1u);
}

TEST(ResultStoreParameters, StoreOfAnotherSchemaVersionIsRefusedAndLeftAlone) {
  const TempDir tmp;
  const fs::path dir = tmp / "old";
  make_store(dir, manifest());
  // As a store written by topomorph before schema 2 would read.
  auto j = nlohmann::json::parse(read_file(dir / schema::kManifestFile));
  j["schema_version"] = 1;
  topomorph::testing::write_text(dir / schema::kManifestFile, j.dump(1));
  const auto before = snapshot(dir);
  const std::string why = refusal(dir, manifest());
  EXPECT_NE(why.find("schema version 1, this topomorph reads version 2"), std::string::npos) << why;
  EXPECT_THROW((void)read_store_info(dir), StoreError);
  EXPECT_EQ(snapshot(dir), before);
}

TEST(ResultStoreParameters, ConsolidatedFileCarriesTheParameters) {
  const TempDir tmp;
  const fs::path dir = tmp / "store";
  {
    auto store = AllPairsStore::open(dir, manifest(), false);
    store.commit_records({ok_pair(0, 1), ok_pair(0, 2), ok_pair(1, 2)});
    store.consolidate({});
  }
  const auto r = testing::run_command("h5dump -a /parameters_json '" + (dir / schema::kResultsFile).string() + "'");
  if (r.exit_code != 0) GTEST_SKIP() << "h5dump is not available: " << r.err;
  EXPECT_NE(r.out.find("geotopo.cover_distance=0.04"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace topomorph
