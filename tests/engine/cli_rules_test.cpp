// SPDX-License-Identifier: GPL-3.0-or-later
// The rules every subcommand follows (issue 14), through the real binary: global flags anywhere,
// option values checked at parse time (exit 64 naming the flag), defaults in every help, and every
// example of every --help accepted as written (TOPOMORPH_PARSE_ONLY; cli_examples_test runs them).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;
namespace fs = std::filesystem;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
CommandResult topomorph(const std::string& args) { return run_command(q(topomorph_binary()) + " " + args); }
std::string sample() { return q(source_dir() / "deploy" / "samples" / "bar_stool.json"); }

/// The lines of a help section ("Subcommands:", "Examples:") up to the next blank line.
std::vector<std::string> section(const std::string& help, const std::string& title) {
  std::vector<std::string> out;
  std::istringstream in(help);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind(title, 0) == 0) {
      inside = true;
      continue;
    }
    if (!inside) continue;
    if (line.find_first_not_of(' ') == std::string::npos) break;
    out.push_back(line.substr(line.find_first_not_of(' ')));
  }
  return out;
}

/// Every subcommand path ("info", "store info", "bench correspond", ...) from the helps themselves.
std::vector<std::string> subcommands(const std::string& prefix = "") {
  std::vector<std::string> out;
  const auto help = topomorph(prefix + " --help");
  EXPECT_EQ(help.exit_code, 0) << prefix;
  for (const std::string& line : section(help.out, "Subcommands:")) {
    const std::string name = prefix.empty() ? line.substr(0, line.find(' ')) : prefix + " " + line.substr(0, line.find(' '));
    out.push_back(name);
    for (const std::string& nested : subcommands(name)) out.push_back(nested);
  }
  return out;
}

TEST(CliRules, GlobalFlagsAreAcceptedAnywhere) {
  for (const std::string& args : {"info " + sample() + " --json", "info --json " + sample(), "--json info " + sample(),
                                  "info " + sample() + " --log-level warn --json"}) {
    const auto r = topomorph(args);
    ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["part_count"], 7) << args;
  }
  const auto v = topomorph("validate " + sample() + " --json");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(nlohmann::json::parse(v.out)["status"], "valid");
  // Nested subcommands too: `store info RESULTS --json` reaches the top-level flag.
  const TempDir tmp;
  const auto store = topomorph("store info " + q(tmp / "absent") + " --json");
  EXPECT_EQ(store.exit_code, 66) << store.err;  // the flag parsed; the store is missing
}

TEST(CliRules, BadValuesAreUsageErrorsNamingTheFlag) {
  const TempDir scratch;
  const fs::path tmp = scratch.path();
  const std::string pair = sample() + " " + sample();
  const std::string coll = " --collection " + q(tmp) + " --out " + q(tmp / "s");
  struct Case {
    std::string args, flag;
  };
  const std::vector<Case> cases = {
      {"correspond --method baseline --threshold nan " + pair, "--threshold"},
      {"correspond --method baseline --threshold -5 " + pair, "--threshold"},
      {"correspond --method baseline --threshold inf " + pair, "--threshold"},
      {"correspond --method baseline --tolerance -1 " + pair, "--tolerance"},
      {"correspond --method baseline --deformed " + q(tmp / "d.json") + " " + pair, "--deformed"},
      {"correspond --threshold 0.3 " + pair, "--threshold"},
      {"correspond --threads -1 " + pair, "--threads"},
      {"correspond --threads 100000 " + pair, "--threads"},
      {"allpairs --batch-seconds -1" + coll, "--batch-seconds"},
      {"allpairs --batch-seconds nan" + coll, "--batch-seconds"},
      {"allpairs --batch-pairs 0" + coll, "--batch-pairs"},
      {"allpairs --shard-size 0" + coll, "--shard-size"},
      {"allpairs --threads 100000" + coll, "--threads"},
      {"store nearest " + q(tmp) + " -k 0", "-k"},
      {"store nearest " + q(tmp) + " -k -3", "-k"},
      {"ingest " + q(tmp) + " --scale 0 --out " + q(tmp / "x.xml"), "--scale"},
      {"ingest " + q(tmp) + " --scale nan --out " + q(tmp / "x.xml"), "--scale"},
      {"ingest " + q(tmp) + " --collection " + q(tmp) + " --out " + q(tmp / "x"), "--collection"},
      {"generate --count 0 --out " + q(tmp / "g"), "--count"},
      {"evaluate --method baseline --collection " + q(tmp) + " --threads 5000", "--threads"},
  };
  for (const Case& c : cases) {
    const auto r = topomorph(c.args);
    EXPECT_EQ(r.exit_code, 64) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find("179769"), std::string::npos) << r.err;  // no 309-digit ranges
  }
}

TEST(CliRules, EveryHelpShowsTheDefaults) {
  const auto allpairs = topomorph("allpairs --help");
  EXPECT_NE(allpairs.out.find("--seed UINT=2026"), std::string::npos) << allpairs.out;
  EXPECT_NE(allpairs.out.find("--batch-seconds FLOAT:FLOAT in [0.01 - 86400]=10"), std::string::npos) << allpairs.out;
  EXPECT_NE(allpairs.out.find("--batch-pairs UINT:INT ≥ 1=256"), std::string::npos) << allpairs.out;
  const auto generate = topomorph("generate --help");
  EXPECT_NE(generate.out.find("--seed UINT=2026"), std::string::npos) << generate.out;
  const auto bench = topomorph("bench correspond --help");
  EXPECT_NE(bench.out.find("--limit-pairs UINT=0"), std::string::npos) << bench.out;
  // One name per idea: the collection is --collection everywhere, the pair limit --limit-pairs.
  for (const char* command :
       {"allpairs", "correspond", "evaluate", "ingest", "bench allpairs", "bench correspond", "bench ingest"}) {
    const auto help = topomorph(std::string(command) + " --help");
    EXPECT_NE(help.out.find("--collection"), std::string::npos) << command;
    EXPECT_EQ(help.out.find("--max-pairs"), std::string::npos) << command;
  }
}

TEST(CliRules, EveryHelpExampleIsAcceptedAsWritten) {
  const auto commands = subcommands();
  ASSERT_GE(commands.size(), 10u);
  std::size_t total = 0;
  for (const std::string& command : commands) {
    const auto help = topomorph(command + " --help");
    ASSERT_EQ(help.exit_code, 0) << command;
    // Examples belong to the command they illustrate (no `topomorph info ...` under `store`).
    for (std::string example : section(help.out, "Examples:")) {
      ++total;
      example = example.substr(0, example.find("   #"));
      EXPECT_NE((" " + example + " ").find(" " + command.substr(0, command.find(' ')) + " "), std::string::npos)
          << command << ": " << example;
      // As the shell would run it, with every topomorph invocation stopping after its parse.
      std::string line = example;
      for (std::size_t at = 0; (at = line.find("topomorph ", at)) != std::string::npos;
           at += topomorph_binary().string().size() + 3)
        line.replace(at, 9, q(topomorph_binary()));
      if (line.rfind("mpirun", 0) == 0) line = line.substr(line.find(q(topomorph_binary())));  // the parse is the rank's
      const auto pipe = line.find(" | ");
      if (pipe != std::string::npos) line = line.substr(0, pipe);
      const auto r = run_command("export TOPOMORPH_PARSE_ONLY=1; " + line);
      EXPECT_EQ(r.exit_code, 0) << command << ": " << example << "\n" << r.err;
    }
  }
  EXPECT_GE(total, 25u);
}

TEST(CliRules, DeformedIsTheSourceEvenWhenTheBackwardSearchWins) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const TempDir tmp;
  const std::string pair = q(dir / "Source" / "SimpleChair1.xml") + " " + q(dir / "Target" / "shortChair01.xml");
  const auto r = topomorph("--json correspond --deformed " + q(tmp / "deformed.json") + " " + pair);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(nlohmann::json::parse(r.out)["direction"], "backward");  // the case of the issue
  const auto source = nlohmann::json::parse(topomorph("--json info --no-meshes " + q(dir / "Source" / "SimpleChair1.xml")).out);
  const auto deformed = nlohmann::json::parse(topomorph("--json info " + q(tmp / "deformed.json")).out);
  std::set<std::string> source_parts;
  for (const auto& p : source["parts"]) source_parts.insert(p["id"].get<std::string>());
  ASSERT_EQ(source_parts.size(), 12u);
  std::set<std::string> deformed_parts;
  for (const auto& p : deformed["parts"]) {
    const std::string id = p["id"].get<std::string>();
    deformed_parts.insert(id.substr(0, id.find('[')));  // split copies are "<part>[k]"
  }
  EXPECT_EQ(deformed_parts, source_parts);
}

TEST(CliRules, OneDirectionReportsNoBackwardEnergy) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const std::string pair = q(dir / "Source" / "SimpleChair1.xml") + " " + q(dir / "Target" / "shortChair01.xml");
  const auto json = topomorph("--json correspond --one-direction " + pair);
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_TRUE(j["energy_backward"].is_null()) << j["energy_backward"];
  EXPECT_EQ(j["direction"], "forward");
  const auto text = topomorph("correspond --one-direction " + pair);
  EXPECT_NE(text.out.find("backward not searched"), std::string::npos) << text.out;
}

}  // namespace
}  // namespace topomorph
