// SPDX-License-Identifier: GPL-3.0-or-later
// All-pairs as users run it: the real binary and matcher (method baseline) on real shape files,
// plain and under mpirun -np 1, 2, 4; stores compared byte for byte; kill -9 of the whole run and
// of one worker rank, then --resume; bad inputs; the h5ls layout.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/common/rng.h"
#include "storage/file_util.h"
#include "storage/shape_io.h"
#include "storage/store_reader.h"
#include "tests/support/graph_builders.h"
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

/// n shapes: tables and chairs, each stretched differently (an affine map keeps contacts valid).
void write_collection(const fs::path& dir, int n) {
  for (int k = 0; k < n; ++k) {
    StructureGraph g = k % 2 == 0 ? simple_table() : simple_chair();
    Rng rng(task_seed(5, static_cast<std::uint64_t>(k)));
    const double sx = rng.uniform(0.7, 1.4), sy = rng.uniform(0.7, 1.4), sz = rng.uniform(0.8, 1.3);
    for (Part& p : g.parts)
      for (Vec3& v : p.controls()) v = Vec3(v.x() * sx, v.y() * sy, v.z() * sz);
    g.name = (k % 2 == 0 ? "table_" : "chair_") + std::to_string(k);
    storage::write_shape(g, dir / (k % 2 == 0 ? "tables" : "chairs") / (g.name + ".json"));
  }
}

std::string results_bytes(const fs::path& store) { return storage::read_file(store / "results.h5"); }

CommandResult allpairs(const fs::path& collection, const fs::path& out, std::string extra = "", const std::string& prefix = "") {
  std::string global;  // --json belongs before the subcommand
  if (const auto at = extra.find("--json"); at != std::string::npos) {
    extra.erase(at, 6);
    global = " --json";
  }
  return run_command(prefix + bin() + global + " allpairs --collection " + q(collection) + " --out " + q(out) +
                     " --method baseline " + extra);
}

/// h5ls -r output as name → description ("Dataset {45}", "Group").
std::map<std::string, std::string> h5ls(const fs::path& file) {
  std::map<std::string, std::string> out;
  std::istringstream in(run_command("h5ls -r " + q(file)).out);
  std::string name, rest;
  while (in >> name && std::getline(in, rest)) out[name] = rest.substr(rest.find_first_not_of(' '));
  return out;
}

class AllPairsProcess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("topomorph-allpairs");
    write_collection(collection(), 10);
    const auto r = allpairs(collection(), reference(), "--threads 1 --shard-size 1");
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path collection() { return dir_->path() / "collection"; }
  static fs::path reference() { return dir_->path() / "reference"; }
  static fs::path fresh(const std::string& name) { return dir_->path() / name; }
  static TempDir* dir_;
};
TempDir* AllPairsProcess::dir_ = nullptr;

TEST_F(AllPairsProcess, ReferenceRunIsCompleteAndConsistent) {
  const auto info = run_command("cd / && " + bin() + " --json store info " + q(reference()));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["shapes"], 10);
  EXPECT_EQ(j["pairs_total"], 45);
  EXPECT_EQ(j["pairs_committed"], 45);
  EXPECT_EQ(j["pairs_failed"], 0);
  EXPECT_EQ(j["complete"], true);
  const auto check = run_command(bin() + " store check " + q(reference()));
  EXPECT_EQ(check.exit_code, 0) << check.out;
  EXPECT_NE(check.out.find("consistent"), std::string::npos);
  const auto nearest = run_command(bin() + " store nearest " + q(reference()) + " table_0 -k 2");
  ASSERT_EQ(nearest.exit_code, 0) << nearest.err;
  EXPECT_NE(nearest.out.find("table_0"), std::string::npos);
}

TEST_F(AllPairsProcess, ThreadsAndShardSizesGiveIdenticalBytes) {
  for (const std::string flags : {"--threads 2 --shard-size 3", "--threads 4 --shard-size 50 --batch-pairs 7"}) {
    const fs::path out = fresh("threads" + std::to_string(flags.size()));
    const auto r = allpairs(collection(), out, flags);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(results_bytes(out), results_bytes(reference())) << flags;
  }
}

TEST_F(AllPairsProcess, MpiRanksGiveIdenticalBytes) {
  for (int np : {1, 2, 4}) {
    const fs::path out = fresh("np" + std::to_string(np));
    const auto r = allpairs(collection(), out, "--threads 1 --shard-size 2 --json", mpirun(np));
    ASSERT_EQ(r.exit_code, 0) << "np " << np << ": " << r.err;
    const auto summary = nlohmann::json::parse(r.out);
    EXPECT_EQ(summary["ranks"], np);
    EXPECT_EQ(summary["pairs_done"], 45);
    EXPECT_EQ(summary["peak_rss_mb"].size(), static_cast<std::size_t>(np));
    EXPECT_EQ(results_bytes(out), results_bytes(reference())) << "np " << np;
  }
}

TEST_F(AllPairsProcess, H5lsShowsTheDocumentedLayout) {
  const auto layout = h5ls(reference() / "results.h5");
  const std::map<std::string, std::string> expected{{"/", "Group"},
                                                    {"/correspondences", "Group"},
                                                    {"/matrices", "Group"},
                                                    {"/shapes", "Group"},
                                                    {"/skipped", "Group"},
                                                    {"/correspondences/pairs", "Dataset {45}"},
                                                    {"/correspondences/row_offsets", "Dataset {11}"},
                                                    {"/correspondences/errors", "Dataset {0}"},
                                                    {"/matrices/distance", "Dataset {10, 10}"},
                                                    {"/matrices/directed_energy", "Dataset {10, 10}"},
                                                    {"/shapes/names", "Dataset {10}"},
                                                    {"/shapes/source_paths", "Dataset {10}"},
                                                    {"/shapes/part_counts", "Dataset {10}"},
                                                    {"/shapes/graph_offsets", "Dataset {11}"},
                                                    {"/skipped/paths", "Dataset {0}"},
                                                    {"/skipped/reasons", "Dataset {0}"}};
  for (const auto& [name, what] : expected) EXPECT_EQ(layout.count(name) ? layout.at(name) : "absent", what) << name;
  for (const char* name : {"/shapes/graph_json", "/correspondences/part_pairs", "/correspondences/unmatched"})
    EXPECT_TRUE(layout.count(name) && layout.at(name).starts_with("Dataset {")) << name;
  EXPECT_EQ(layout.size(), expected.size() + 3);
  const auto attrs = run_command("h5dump -A -g / " + q(reference() / "results.h5"));
  EXPECT_NE(attrs.out.find("schema_version"), std::string::npos);
  EXPECT_NE(attrs.out.find("topomorph-results"), std::string::npos);
}

/// Starts a run in the background; returns its pid (the shell execs it).
pid_t spawn(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::execl("/bin/sh", "sh", "-c", ("exec env " + command + " >/dev/null 2>&1").c_str(), nullptr);
    ::_exit(127);
  }
  return pid;
}

std::size_t journal_lines(const fs::path& store) {
  std::ifstream in(store / "journal.log");
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

/// Waits until the journal has `lines` lines (or the process ended); true when it got there.
bool wait_for_commits(const fs::path& store, std::size_t lines, pid_t pid) {
  for (int k = 0; k < 3000; ++k) {
    if (journal_lines(store) >= lines) return true;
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

TEST_F(AllPairsProcess, KillNineMidRunThenResumeMatches) {
  const fs::path out = fresh("killed");
  const pid_t pid = spawn(bin() + " allpairs --collection " + q(collection()) + " --out " + q(out) +
                          " --method baseline --threads 1 --shard-size 1 --batch-pairs 2");
  const bool mid = wait_for_commits(out, 3, pid);
  ::kill(pid, SIGKILL);
  wait_exit(pid);
  if (!mid) GTEST_SKIP() << "the run finished before it could be killed (machine too fast for this collection)";
  EXPECT_FALSE(fs::exists(out / "results.h5"));
  const auto info = run_command(bin() + " --json store info " + q(out));
  ASSERT_EQ(info.exit_code, 0) << info.err;  // readable after kill -9
  const auto before = nlohmann::json::parse(info.out)["pairs_committed"].get<int>();
  EXPECT_GT(before, 0);
  EXPECT_LT(before, 45);
  const auto resumed = allpairs(collection(), out, "--resume --threads 2 --json");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto s = nlohmann::json::parse(resumed.out);
  EXPECT_EQ(s["pairs_before"].get<int>(), before);
  EXPECT_EQ(s["pairs_done"].get<int>(), 45 - before);  // nothing lost, nothing twice
  EXPECT_EQ(results_bytes(out), results_bytes(reference()));
  EXPECT_EQ(run_command(bin() + " store check " + q(out)).exit_code, 0);
}

/// The parent pid of a process (0 when it is gone).
pid_t parent_of(const std::string& pid) {
  std::ifstream stat("/proc/" + pid + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');  // the command name may contain spaces
  if (close == std::string::npos) return 0;
  std::istringstream rest(text.substr(close + 2));
  char state = 0;
  pid_t ppid = 0;
  rest >> state >> ppid;
  return ppid;
}

/// Pids of the ranks `launcher` (our own mpirun) started whose environment says they are `rank`;
/// never a process of another job running at the same time.
std::vector<pid_t> rank_pids(pid_t launcher, int rank) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos || parent_of(name) != launcher) continue;
    std::ifstream env(e.path() / "environ", std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(env)), std::istreambuf_iterator<char>());
    std::ifstream cmd(e.path() / "cmdline", std::ios::binary);
    std::string cmdline((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
    if (cmdline.find("allpairs") == std::string::npos || cmdline.find("mpirun") != std::string::npos) continue;
    if (text.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') != std::string::npos)
      out.push_back(std::stoi(name));
  }
  return out;
}

TEST(AllPairsMpi, KillNineOfOneWorkerRankThenResumeMatches) {
  // A larger collection than the suite's, matched by GeoTopo (≈ 10 ms a pair, not the baseline's
  // sub-millisecond): the job is still computing when a rank is killed. With baseline pairs the
  // ranks could finish every pair while rank 0's writer, slowed by a loaded machine, still lagged
  // behind the journal lines this test waits for.
  const TempDir tmp("topomorph-rank-kill");
  write_collection(tmp / "c", 18);
  const int pairs = 18 * 17 / 2;
  const auto geotopo_allpairs = [&](const std::string& prefix, const std::string& global, const fs::path& out,
                                    const std::string& extra) {
    return prefix + bin() + global + " allpairs --collection " + q(tmp / "c") + " --out " + q(out) + " --method geotopo" + extra;
  };
  ASSERT_EQ(run_command(geotopo_allpairs("", "", tmp / "reference", " --threads 2")).exit_code, 0);
  const fs::path out = tmp / "worker-killed";
  const pid_t pid = spawn(geotopo_allpairs(mpirun(3), "", out, " --threads 1 --shard-size 1 --batch-pairs 2"));
  const bool mid = wait_for_commits(out, 2, pid);
  std::vector<pid_t> workers;
  for (int k = 0; k < 200 && workers.empty() && mid; ++k) {
    workers = rank_pids(pid, 2);
    if (workers.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const bool killed =
      !workers.empty() && journal_lines(out) * 2 < static_cast<std::size_t>(pairs) && ::kill(workers.front(), SIGKILL) == 0;
  const int code = wait_exit(pid);
  if (!killed) GTEST_SKIP() << "the run finished before a worker could be killed";
  EXPECT_NE(code, 0);  // Open MPI 4.1 ends the whole job when one rank dies (ECOSYSTEM-NOTES 4)
  const auto info = run_command(bin() + " --json store info " + q(out));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const int before = nlohmann::json::parse(info.out)["pairs_committed"].get<int>();
  EXPECT_LT(before, pairs);
  const auto resumed = run_command(geotopo_allpairs(mpirun(2), " --json", out, " --resume"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto s = nlohmann::json::parse(resumed.out);
  EXPECT_EQ(s["pairs_before"].get<int>(), before);
  EXPECT_EQ(s["pairs_done"].get<int>(), pairs - before);  // nothing lost, nothing twice
  EXPECT_EQ(results_bytes(out), results_bytes(tmp / "reference"));
  EXPECT_EQ(run_command(bin() + " store check " + q(out)).exit_code, 0);
}

TEST_F(AllPairsProcess, SigintCommitsAndExits75ThenResumeMatches) {
  const fs::path out = fresh("sigint");
  const pid_t pid = spawn(bin() + " allpairs --collection " + q(collection()) + " --out " + q(out) +
                          " --method baseline --threads 1 --shard-size 1 --batch-pairs 2");
  const bool mid = wait_for_commits(out, 2, pid);
  ::kill(pid, SIGINT);
  const int code = wait_exit(pid);
  if (!mid) GTEST_SKIP() << "the run finished before the signal";
  EXPECT_EQ(code, 75);
  const auto resumed = allpairs(collection(), out, "--resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(results_bytes(out), results_bytes(reference()));
}

TEST_F(AllPairsProcess, LimitThenResumeAndRefusals) {
  const fs::path out = fresh("limited");
  const auto first = allpairs(collection(), out, "--limit-pairs 10 --json");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(nlohmann::json::parse(first.out)["pairs_done"], 10);
  const auto again = allpairs(collection(), out);
  EXPECT_EQ(again.exit_code, 74);
  EXPECT_NE(again.err.find("--resume"), std::string::npos) << again.err;
  const auto seed = allpairs(collection(), out, "--resume --seed 3");
  EXPECT_EQ(seed.exit_code, 74);
  EXPECT_NE(seed.err.find("refusing to mix runs"), std::string::npos) << seed.err;
  const fs::path other = fresh("other-collection");
  write_collection(other, 4);
  const auto mixed = allpairs(other, out, "--resume");
  EXPECT_EQ(mixed.exit_code, 74);
  EXPECT_NE(mixed.err.find("another collection"), std::string::npos) << mixed.err;
  const auto rest = allpairs(collection(), out, "--resume");
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  EXPECT_EQ(results_bytes(out), results_bytes(reference()));
}

TEST_F(AllPairsProcess, UnwritableStoreIsAClearErrorAndKeepsCommittedWork) {
  const auto devnull = allpairs(collection(), "/dev/null/results");
  EXPECT_EQ(devnull.exit_code, 73) << devnull.err;
  EXPECT_NE(devnull.err.find("/dev/null/results"), std::string::npos) << devnull.err;
  // The next batch file cannot be created (its temporary name is taken by a folder; root ignores
  // permissions): the run fails with a clear error, and what was committed before stays intact.
  const fs::path out = fresh("unwritable");
  ASSERT_EQ(allpairs(collection(), out, "--limit-pairs 6").exit_code, 0);
  fs::create_directories(out / "batches" / ".batch-00000001.h5.tmp");
  const auto failed = allpairs(collection(), out, "--resume");
  EXPECT_EQ(failed.exit_code, 74) << failed.err;
  EXPECT_NE(failed.err.find("batch-00000001.h5"), std::string::npos) << failed.err;
  EXPECT_EQ(run_command(bin() + " store check " + q(out)).exit_code, 0);
  fs::remove(out / "batches" / ".batch-00000001.h5.tmp");
  const auto rest = allpairs(collection(), out, "--resume --json");
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  EXPECT_EQ(nlohmann::json::parse(rest.out)["pairs_before"], 6);
  EXPECT_EQ(results_bytes(out), results_bytes(reference()));
}

TEST(AllPairsBadInput, UnreadableShapeIsNamedAndSkipBadRecordsIt) {
  const TempDir tmp;
  write_collection(tmp / "c", 4);
  write_text(tmp / "c" / "broken" / "broken_chair.xml", "<document><node>");
  const auto r = allpairs(tmp / "c", tmp / "out");
  EXPECT_EQ(r.exit_code, 65) << r.err;
  EXPECT_NE(r.err.find("broken_chair.xml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out" / "journal.log"));                   // nothing computed
  const auto ranks = allpairs(tmp / "c", tmp / "out-mpi", "", mpirun(2));  // every rank stops cleanly, none hangs
  EXPECT_NE(ranks.exit_code, 0);
  EXPECT_NE(ranks.err.find("broken_chair.xml"), std::string::npos) << ranks.err;
  const auto skipped = allpairs(tmp / "c", tmp / "out2", "--skip-bad");
  ASSERT_EQ(skipped.exit_code, 0) << skipped.err;
  const auto info = run_command(bin() + " --json store info " + q(tmp / "out2"));
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["shapes"], 4);
  ASSERT_EQ(j["skipped_files"].size(), 1u);
  EXPECT_NE(j["skipped_files"][0]["path"].get<std::string>().find("broken_chair.xml"), std::string::npos);
  const auto h5 = run_command("h5dump -d /skipped/paths " + q(tmp / "out2" / "results.h5"));
  EXPECT_NE(h5.out.find("broken_chair.xml"), std::string::npos);
}

TEST(AllPairsBadInput, DuplicateNamesAndMissingCollection) {
  const TempDir tmp;
  write_collection(tmp / "c", 3);
  storage::write_shape(simple_table(), tmp / "c" / "more" / "table_0.json");
  const auto dup = allpairs(tmp / "c", tmp / "out");
  EXPECT_EQ(dup.exit_code, 65) << dup.err;
  EXPECT_NE(dup.err.find("tables/table_0.json"), std::string::npos) << dup.err;
  EXPECT_NE(dup.err.find("more/table_0.json"), std::string::npos) << dup.err;
  const auto missing = allpairs(tmp / "absent", tmp / "out");
  EXPECT_EQ(missing.exit_code, 66) << missing.err;
}

}  // namespace
}  // namespace topomorph

namespace topomorph {
namespace {

TEST(AllPairsGeoTopo, IdenticalBytesAcrossThreadsShardsAndRanks) {
  const TempDir tmp("topomorph-geotopo");
  write_collection(tmp / "c", 6);
  auto run = [&](const std::string& name, const std::string& flags, const std::string& prefix = "") {
    return run_command(prefix + bin() + " allpairs --collection " + q(tmp / "c") + " --out " + q(tmp / name) +
                       " --method geotopo --seed 11 " + flags);
  };
  const auto serial = run("serial", "--threads 1 --shard-size 1");
  ASSERT_EQ(serial.exit_code, 0) << serial.err;
  const auto threads = run("threads", "--threads 2 --shard-size 4");
  ASSERT_EQ(threads.exit_code, 0) << threads.err;
  const auto ranks = run("ranks", "--threads 1 --shard-size 2", mpirun(2));
  ASSERT_EQ(ranks.exit_code, 0) << ranks.err;
  const std::string expected = results_bytes(tmp / "serial");
  EXPECT_EQ(results_bytes(tmp / "threads"), expected);
  EXPECT_EQ(results_bytes(tmp / "ranks"), expected);
  const auto pair = storage::StoreReader::open(tmp / "serial")->pair(0, 1);
  ASSERT_TRUE(pair);
  EXPECT_TRUE(pair->ok) << pair->error;
  EXPECT_FALSE(pair->part_pairs.empty());
  EXPECT_EQ(run_command(bin() + " store check " + q(tmp / "serial")).exit_code, 0);
}

}  // namespace
}  // namespace topomorph
