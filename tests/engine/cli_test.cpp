// SPDX-License-Identifier: GPL-3.0-or-later
// The real binary, run as a user would: exit codes, stdout data, stderr logs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

CommandResult topomorph(const std::string& args) { return run_command("'" + topomorph_binary().string() + "' " + args); }

std::string sample() { return "'" + (source_dir() / "deploy" / "samples" / "bar_stool.json").string() + "'"; }

TEST(Cli, InfoOnTheShippedSample) {
  const auto r = topomorph("info " + sample());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("7 parts"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rotation"), std::string::npos);
  EXPECT_NE(r.out.find("reflection"), std::string::npos);
}

TEST(Cli, InfoJsonIsDataOnlyOnStdout) {
  const auto r = topomorph("--json info " + sample());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["part_count"], 7);
  EXPECT_EQ(doc["groups"][0]["kind"], "rotation");
  EXPECT_EQ(doc["parts"][0]["kind"], "sheet");
}

TEST(Cli, InfoOnBothRealShapes) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const auto s = topomorph("--json info '" + (dir / "Source" / "SimpleChair1.xml").string() + "'");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto js = nlohmann::json::parse(s.out);
  EXPECT_EQ(js["part_count"], 12);
  EXPECT_EQ(js["contact_count"], 16);
  EXPECT_EQ(js["group_count"], 3);
  const auto t = topomorph("--json info '" + (dir / "Target" / "shortChair01.xml").string() + "'");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto jt = nlohmann::json::parse(t.out);
  EXPECT_EQ(jt["part_count"], 10);
  EXPECT_EQ(jt["contact_count"], 12);
  EXPECT_EQ(jt["group_count"], 3);
}

TEST(Cli, ValidateExitCodes) {
  const TempDir tmp;
  EXPECT_EQ(topomorph("validate " + sample()).exit_code, 0);
  // Parses, but a group has one member: invalid (1).
  write_text(tmp / "one_member.json", R"({"format":"topomorph-graph","version":1,"parts":[
    {"id":"a","kind":"curve","controls":[2],"points":[[0,0,0],[0,0,1]]}],"groups":[{"members":["a"]}]})");
  const auto invalid = topomorph("validate '" + (tmp / "one_member.json").string() + "'");
  EXPECT_EQ(invalid.exit_code, 1) << invalid.out;
  EXPECT_NE(invalid.out.find("group 0"), std::string::npos);
  write_text(tmp / "broken.xml", "<document><node>");
  const auto unreadable = topomorph("validate '" + (tmp / "broken.xml").string() + "'");
  EXPECT_EQ(unreadable.exit_code, 2);
  EXPECT_NE(unreadable.out.find("broken.xml"), std::string::npos);
  EXPECT_EQ(topomorph("validate '" + (tmp / "absent.xml").string() + "'").exit_code, 2);
}

TEST(Cli, ConvertRoundTripAndExitCodes) {
  const TempDir tmp;
  const std::string xml = "'" + (tmp / "stool.xml").string() + "'";
  const std::string json = "'" + (tmp / "out" / "stool.json").string() + "'";
  ASSERT_EQ(topomorph("convert " + sample() + " " + xml).exit_code, 0);
  ASSERT_EQ(topomorph("convert " + xml + " " + json).exit_code, 0);
  const auto a = topomorph("--json info " + sample()), b = topomorph("--json info " + json);
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  ja.erase("name");
  jb.erase("name");
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(topomorph("convert " + sample() + " '" + (tmp / "x.obj").string() + "'").exit_code, 73);
}

TEST(Cli, UsageMissingInputAndBadDataFollowSysexits) {
  const TempDir tmp;
  EXPECT_EQ(topomorph("").exit_code, 64);
  EXPECT_EQ(topomorph("info").exit_code, 64);
  EXPECT_EQ(topomorph("no-such-command").exit_code, 64);
  const auto missing = topomorph("info '" + (tmp / "absent.xml").string() + "'");
  EXPECT_EQ(missing.exit_code, 66);
  EXPECT_NE(missing.err.find("absent.xml"), std::string::npos);
  write_text(tmp / "nan.xml",
             "<document><node><id>a</id><type>CURVE</type><controls><c>2</c></controls>"
             "<point>0 0 nan</point><point>0 0 1</point></node></document>");
  const auto bad = topomorph("info '" + (tmp / "nan.xml").string() + "'");
  EXPECT_EQ(bad.exit_code, 65);
  EXPECT_NE(bad.err.find("node 'a'"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty());
}

TEST(Cli, HelpAndVersion) {
  const auto help = topomorph("info --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Examples:"), std::string::npos);
  const auto version = topomorph("--version");
  EXPECT_EQ(version.exit_code, 0);
  for (const char* lib : {"Eigen", "oneTBB", "CGAL", "HDF5", "MPI", "gRPC", "protobuf", "spdlog"})
    EXPECT_NE(version.out.find(lib), std::string::npos) << lib;
}

}  // namespace
}  // namespace topomorph
