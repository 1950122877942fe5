// SPDX-License-Identifier: GPL-3.0-or-later
// `topomorph blends RESULTS` as users run it (issue 11): the real binary on a real all-pairs store of
// generated shapes with meshes; blends.h5 compared byte for byte across threads and mpirun ranks;
// kill -9 of one worker rank then --resume; pairs files with errors; `store info` / `store check`
// over the blend run; `mesh RESULTS --pair A B --path P --index I`.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "core/synthetic/collection.h"
#include "storage/file_util.h"
#include "storage/obj_io.h"
#include "storage/shape_io.h"
#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;
namespace fs = std::filesystem;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
std::string bin() { return q(topomorph_binary()); }
// ECOSYSTEM-NOTES 5 and 6: as root, oversubscribed, unbound so each rank's oneTBB sees the cores.
std::string mpirun(int np) {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
         "mpirun --allow-run-as-root --oversubscribe --bind-to none -np " +
         std::to_string(np) + " ";
}

/// A generated shape on disk: its graph as JSON and one OBJ per part beside it.
void save_with_meshes(StructureGraph g, const fs::path& dir, const std::string& stem) {
  fs::create_directories(dir / (stem + "_meshes"));
  for (PartId p : g.parts.ids()) {
    const std::string file = stem + "_meshes/" + std::to_string(p.index()) + ".obj";
    storage::write_obj(*g.parts[p].mesh, dir / file);
    g.parts[p].mesh_path = file;
  }
  g.name = stem;
  storage::write_shape(g, dir / (stem + ".json"));
}

/// Four chairs and two tables of the synthetic generator, with meshes.
void write_collection(const fs::path& dir) {
  for (std::size_t k = 0; k < 4; ++k)
    save_with_meshes(generate_shape(Category::Chair, {}, shape_seed(11, Category::Chair, k)).graph, dir,
                     "chair_" + std::to_string(k));
  for (std::size_t k = 0; k < 2; ++k)
    save_with_meshes(generate_shape(Category::Table, {}, shape_seed(11, Category::Table, k)).graph, dir,
                     "table_" + std::to_string(k));
}

CommandResult blends(const fs::path& store, const std::string& extra, const std::string& prefix = "") {
  return run_command(prefix + bin() + " --json --log-level warn blends " + q(store) + " " + extra);
}

std::string blends_bytes(const fs::path& store, const std::string& run) {
  return storage::read_file(store / "blends" / run / "blends.h5");
}

/// Starts a command in the background in its own process group; returns its pid.
pid_t spawn(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::execl("/bin/sh", "sh", "-c", ("exec env " + command + " >/dev/null 2>&1").c_str(), nullptr);
    ::_exit(127);
  }
  return pid;
}

std::size_t journal_lines(const fs::path& run) {
  std::ifstream in(run / "journal.log");
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

bool wait_for_commits(const fs::path& run, std::size_t lines, pid_t pid) {
  for (int k = 0; k < 6000; ++k) {
    if (journal_lines(run) >= lines) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

pid_t parent_of(const std::string& pid) {
  std::ifstream stat("/proc/" + pid + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream rest(text.substr(close + 2));
  char state = 0;
  pid_t ppid = 0;
  rest >> state >> ppid;
  return ppid;
}

/// Pids of the ranks our own mpirun `launcher` started whose environment says they are `rank`.
std::vector<pid_t> rank_pids(pid_t launcher, int rank) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos || parent_of(name) != launcher) continue;
    std::ifstream env(e.path() / "environ", std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(env)), std::istreambuf_iterator<char>());
    std::ifstream cmd(e.path() / "cmdline", std::ios::binary);
    std::string cmdline((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
    if (cmdline.find("blends") == std::string::npos || cmdline.find("mpirun") != std::string::npos) continue;
    if (text.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') != std::string::npos)
      out.push_back(std::stoi(name));
  }
  return out;
}

constexpr const char* kSmall = "--pairs nearest:1 --paths 5 --inbetweens 4 -k 2";

class BlendsProcess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("topomorph-blends");
    write_collection(collection());
    const auto all = run_command(bin() + " allpairs --collection " + q(collection()) + " --out " + q(store()) +
                                 " --method baseline --threads 2");
    ASSERT_EQ(all.exit_code, 0) << all.err;
    const auto ref = blends(store(), std::string(kSmall) + " --threads 1 --run reference");
    ASSERT_EQ(ref.exit_code, 0) << ref.err << ref.out;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path collection() { return dir_->path() / "collection"; }
  static fs::path store() { return dir_->path() / "store"; }
  static TempDir* dir_;
};
TempDir* BlendsProcess::dir_ = nullptr;

TEST_F(BlendsProcess, ReferenceRunHoldsTheNearestPairsDeduplicated) {
  const auto nearest = run_command(bin() + " --json store nearest " + q(store()) + " -k 1");
  ASSERT_EQ(nearest.exit_code, 0) << nearest.err;
  std::set<std::pair<std::string, std::string>> expected;
  for (const auto& row : nlohmann::json::parse(nearest.out)) {
    std::string a = row["shape"], b = row["nearest"][0]["shape"];
    expected.insert({std::min(a, b), std::max(a, b)});
  }
  const auto info = run_command(bin() + " --json store info " + q(store()));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  ASSERT_EQ(j["blend_runs"].size(), 1u) << info.out;
  const auto& run = j["blend_runs"][0];
  EXPECT_EQ(run["name"], "reference");
  EXPECT_EQ(run["pairs"].size(), expected.size());
  std::set<std::pair<std::string, std::string>> got;
  for (const auto& p : run["pairs"]) {
    got.insert({std::min<std::string>(p["source"], p["target"]), std::max<std::string>(p["source"], p["target"])});
    EXPECT_EQ(p["committed"], 5);
  }
  EXPECT_EQ(got, expected);
  EXPECT_EQ(run["complete"], true);
  const auto check = run_command(bin() + " store check " + q(store()));
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("blend run reference"), std::string::npos) << check.out;
}

TEST_F(BlendsProcess, ThreadsAndMpiRanksGiveIdenticalBytes) {
  const auto two = blends(store(), std::string(kSmall) + " --threads 2 --batch-paths 3 --run threads2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(blends_bytes(store(), "threads2"), blends_bytes(store(), "reference"));
  for (int np : {1, 2}) {
    const std::string run = "np" + std::to_string(np);
    const auto r = blends(store(), std::string(kSmall) + " --threads 1 --run " + run, mpirun(np));
    ASSERT_EQ(r.exit_code, 0) << "np " << np << ": " << r.err;
    const auto s = nlohmann::json::parse(r.out);
    EXPECT_EQ(s["ranks"], np);
    EXPECT_EQ(s["peak_rss_mb"].size(), static_cast<std::size_t>(np));
    EXPECT_EQ(blends_bytes(store(), run), blends_bytes(store(), "reference")) << "np " << np;
  }
}

TEST_F(BlendsProcess, KillNineOfOneWorkerRankThenResumeMatches) {
  // Every pair, more paths: long enough that the job is still running when a rank is killed.
  const std::string flags = "--pairs all --paths 8 --inbetweens 6 -k 2 --threads 1";
  ASSERT_EQ(blends(store(), flags + " --run all-reference").exit_code, 0);
  const fs::path run = store() / "blends" / "all-killed";
  const pid_t pid = spawn(mpirun(3) + bin() + " blends " + q(store()) + " " + flags + " --run all-killed --batch-paths 1");
  const bool mid = wait_for_commits(run, 3, pid);
  std::vector<pid_t> workers;
  for (int k = 0; k < 200 && workers.empty() && mid; ++k) {
    workers = rank_pids(pid, 2);
    if (workers.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const std::size_t total = 15 * 8;
  const bool killed = !workers.empty() && journal_lines(run) * 2 < total && ::kill(workers.front(), SIGKILL) == 0;
  const int code = wait_exit(pid);
  if (!killed) GTEST_SKIP() << "the run finished before a worker could be killed";
  EXPECT_NE(code, 0);  // Open MPI ends the whole job when one rank dies
  EXPECT_FALSE(fs::exists(run / "blends.h5"));
  const auto resumed = blends(store(), flags + " --run all-killed --resume", mpirun(2));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto s = nlohmann::json::parse(resumed.out);
  EXPECT_GT(s["paths_before"].get<int>(), 0);
  EXPECT_EQ(s["paths_before"].get<std::size_t>() + s["paths_done"].get<std::size_t>(), total);  // nothing lost or twice
  EXPECT_EQ(blends_bytes(store(), "all-killed"), blends_bytes(store(), "all-reference"));
  EXPECT_EQ(run_command(bin() + " store check " + q(store())).exit_code, 0);
  // The same run again without --resume is refused; with other parameters it is not mixed in.
  const auto again = blends(store(), flags + " --run all-killed");
  EXPECT_NE(again.exit_code, 0);
  EXPECT_NE(again.err.find("--resume"), std::string::npos) << again.err;
  const auto other = blends(store(), "--pairs all --paths 8 --inbetweens 6 -k 2 --seed 4 --run all-killed --resume");
  EXPECT_NE(other.exit_code, 0);
  EXPECT_NE(other.err.find("refusing to mix runs"), std::string::npos) << other.err;
}

TEST_F(BlendsProcess, PairsFilesAreReadInOrderAndTheirErrorsNameTheLine) {
  const fs::path file = dir_->path() / "pairs.txt";
  write_text(file, "# picked by hand\ntable_1 chair_2\n\nchair_0 chair_3\n");
  const auto ok = blends(store(), "--pairs " + q(file) + " --paths 2 --inbetweens 3 --run picked");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto s = nlohmann::json::parse(ok.out);
  ASSERT_EQ(s["per_pair"].size(), 2u);
  EXPECT_EQ(s["per_pair"][0]["source"], "table_1");  // orientation as written
  EXPECT_EQ(s["per_pair"][0]["target"], "chair_2");
  EXPECT_EQ(s["per_pair"][1]["source"], "chair_0");
  const std::pair<const char*, const char*> bad[] = {
      {"chair_0 chair_1\nchair_0 sofa_9\n", "pairs.txt:2: the store has no shape 'sofa_9'"},
      {"chair_0 chair_1 chair_2\n", "pairs.txt:1: expected `SOURCE TARGET`"},
      {"chair_0 chair_0\n", "pairs.txt:1: shape 'chair_0' paired with itself"},
      {"chair_0 chair_1\nchair_0 chair_1\n", "pairs.txt:2: pair chair_0 chair_1 repeats line 1"},
      {"# nothing\n", "names no pair"}};
  for (const auto& [text, message] : bad) {
    write_text(file, text);
    const auto r = blends(store(), "--pairs " + q(file) + " --paths 2 --inbetweens 3 --run bad");
    EXPECT_EQ(r.exit_code, 65) << text << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(store() / "blends" / "bad"));
  const auto missing = blends(store(), "--pairs nearest:x --paths 2 --run bad");
  EXPECT_EQ(missing.exit_code, 65) << missing.err;
  EXPECT_NE(missing.err.find("nearest:K"), std::string::npos) << missing.err;
}

TEST_F(BlendsProcess, MeshPairOfABlendsRunAndItsErrors) {
  const auto show = run_command(bin() + " --json store info " + q(store()));
  ASSERT_EQ(show.exit_code, 0) << show.err;
  const auto info = nlohmann::json::parse(show.out);
  nlohmann::json pair;
  for (const auto& run : info["blend_runs"])
    if (run["name"] == "reference") pair = run["pairs"][0];
  ASSERT_FALSE(pair.is_null()) << show.out;
  const std::string a = pair["source"], b = pair["target"];
  // Path 0 (the default schedule) of the pair: its first kept in-between.
  const auto listed =
      run_command(bin() + " --json blend-show " + q(store() / "blends" / "reference") + " --pair " + a + " " + b + " --path 0");
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  const auto ibs = nlohmann::json::parse(listed.out)["inbetweens"];
  ASSERT_FALSE(ibs.empty()) << listed.out;
  const int index = ibs[0]["index"];
  const fs::path out = dir_->path() / "ib.obj";
  const std::string base = bin() + " --json mesh " + q(store()) + " --run reference --pair " + a + " " + b;
  const auto mesh = run_command(base + " --path 0 --index " + std::to_string(index) + " --out " + q(out));
  ASSERT_EQ(mesh.exit_code, 0) << mesh.err;
  const auto m = nlohmann::json::parse(mesh.out);
  EXPECT_GT(m["faces"].get<int>(), 100);
  EXPECT_EQ(storage::read_obj(out).faces.size(), m["faces"].get<std::size_t>());
  const auto bad_path = run_command(base + " --path 5 --index 0 --out " + q(out));
  EXPECT_EQ(bad_path.exit_code, 65) << bad_path.err;
  EXPECT_NE(bad_path.err.find("no path 5 (its paths are 0 to 4)"), std::string::npos) << bad_path.err;
  const auto bad_index = run_command(base + " --path 0 --index 99 --out " + q(out));
  EXPECT_EQ(bad_index.exit_code, 65) << bad_index.err;
  EXPECT_NE(bad_index.err.find("no in-between 99"), std::string::npos) << bad_index.err;
  const auto bad_pair = run_command(bin() + " mesh " + q(store()) + " --run reference --pair " + b + "x " + a +
                                    " --path 0 --index 0 --out " + q(out));
  EXPECT_EQ(bad_pair.exit_code, 65) << bad_pair.err;
  EXPECT_NE(bad_pair.err.find("no pair " + b + "x -> " + a), std::string::npos) << bad_pair.err;
  const auto bad_run =
      run_command(bin() + " mesh " + q(store()) + " --run nope --pair " + a + " " + b + " --path 0 --index 0 --out " + q(out));
  EXPECT_EQ(bad_run.exit_code, 66) << bad_run.err;
}

}  // namespace
}  // namespace topomorph
