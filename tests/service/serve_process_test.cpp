// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of `topomorph serve` and `topomorph query` as real processes: the start-up refusals (exit
// 64), `query nearest` printing exactly what `store nearest` prints, tokens, exit codes of errors,
// and a graceful stop on SIGTERM.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "storage/allpairs_store.h"
#include "tests/support/store_fixtures.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

namespace fs = std::filesystem;
using testing::run_command;
using testing::TempDir;

std::string bin() { return TOPOMORPH_BINARY; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

fs::path make_store(const TempDir& tmp) {
  const fs::path dir = tmp / "store";
  auto store = storage::AllPairsStore::open(dir, testing::small_manifest(9, "baseline", 3), false);
  store.commit_records(testing::fixture_pairs(9));
  store.consolidate({});
  return dir;
}

/// A `topomorph serve` process on an ephemeral loopback port, stopped with SIGTERM at scope exit.
class ServeProcess {
 public:
  ServeProcess(const TempDir& tmp, const fs::path& store, const std::string& flags) : out_(tmp / "serve.out") {
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string command = "exec " + bin() + " serve " + q(store) + " --listen 127.0.0.1:0 " + flags + " >" + q(out_) +
                                  " 2>" + q(tmp / "serve.err");
      ::execl("/bin/sh", "sh", "-c", command.c_str(), nullptr);
      ::_exit(127);
    }
    const std::regex line("listening 127\\.0\\.0\\.1:0 port ([0-9]+)");
    for (int k = 0; k < 2000 && port_ == 0; ++k) {
      std::ifstream in(out_);
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::smatch m;
      if (std::regex_search(text, m, line))
        port_ = std::stoi(m[1]);
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ~ServeProcess() {
    if (pid_ > 0 && !stopped_) (void)stop();
  }
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  /// SIGTERM, then the exit status (-1 when it did not exit within 20 s, then it is killed).
  int stop() {
    stopped_ = true;
    ::kill(pid_, SIGTERM);
    for (int k = 0; k < 2000; ++k) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    return -1;
  }

 private:
  fs::path out_;
  pid_t pid_ = -1;
  int port_ = 0;
  bool stopped_ = false;
};

TEST(ServeCommand, RefusesANonLoopbackAddressWithoutATokenWithExit64) {
  const TempDir tmp;
  const fs::path store = make_store(tmp);
  const auto r = run_command(bin() + " serve " + q(store) + " --listen 0.0.0.0:0");
  EXPECT_EQ(r.exit_code, 64);
  EXPECT_NE(r.err.find("--token-file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("non-loopback"), std::string::npos) << r.err;
  const auto half = run_command(bin() + " serve " + q(store) + " --tls-cert " + q(store / "manifest.json"));
  EXPECT_EQ(half.exit_code, 64) << half.err;
  const auto missing = run_command(bin() + " serve " + q(tmp / "none") + " --listen 127.0.0.1:0");
  EXPECT_EQ(missing.exit_code, 66) << missing.err;
}

TEST(QueryCommand, NearestPrintsWhatStoreNearestPrintsAndStopsOnSigterm) {
  const TempDir tmp;
  const fs::path store = make_store(tmp);
  ServeProcess server(tmp, store, "");
  ASSERT_GT(server.port(), 0) << "the server printed no port";
  // The same flags give the same answer: the default (covered), each kind, and another λ.
  for (const char* json : {"", "--json "})
    for (const char* flags : {"", " --distance energy", " --distance mean-energy", " --distance covered --uncovered-weight 2"}) {
      const auto via_server = run_command(bin() + " " + json + "query " + server.address() + " nearest shape3 -k 4" + flags);
      const auto direct = run_command(bin() + " " + json + "store nearest " + q(store) + " shape3 -k 4" + flags);
      ASSERT_EQ(via_server.exit_code, 0) << via_server.err;
      ASSERT_EQ(direct.exit_code, 0) << direct.err;
      EXPECT_EQ(via_server.out, direct.out) << flags;
    }
  const auto status = run_command(bin() + " --json query " + server.address() + " status");
  ASSERT_EQ(status.exit_code, 0) << status.err;
  const auto s = nlohmann::json::parse(status.out);
  EXPECT_EQ(s["pairs_committed"].get<int>(), 36);
  EXPECT_TRUE(s["complete"].get<bool>());

  const auto distance = run_command(bin() + " --json query " + server.address() + " distance shape1 shape2");
  ASSERT_EQ(distance.exit_code, 0) << distance.err;
  EXPECT_EQ(nlohmann::json::parse(distance.out)["distance"].get<double>(), testing::fixture_pair(1, 2).energy);
  const auto corr = run_command(bin() + " --json query " + server.address() + " correspondence shape2 shape1");
  ASSERT_EQ(corr.exit_code, 0) << corr.err;
  const auto c = nlohmann::json::parse(corr.out);
  EXPECT_EQ(c["state"], "computed");
  EXPECT_EQ(c["matches"].size(), 3u);
  EXPECT_EQ(c["unmatched_source"], nlohmann::json::array({4}));
  const auto text = run_command(bin() + " query " + server.address() + " correspondence shape1 shape2");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("shape1 -> shape2: computed"), std::string::npos) << text.out;
  const auto shapes = run_command(bin() + " --json query " + server.address() + " shapes --limit 2");
  ASSERT_EQ(shapes.exit_code, 0) << shapes.err;
  EXPECT_EQ(nlohmann::json::parse(shapes.out).size(), 2u);

  const auto unknown = run_command(bin() + " query " + server.address() + " nearest nope -k 2");
  EXPECT_EQ(unknown.exit_code, 65);
  EXPECT_NE(unknown.err.find("NOT_FOUND"), std::string::npos) << unknown.err;
  EXPECT_EQ(server.stop(), 0);
  const auto gone = run_command(bin() + " query " + server.address() + " --timeout 1 status");
  EXPECT_EQ(gone.exit_code, 69) << gone.err;
}

TEST(QueryCommand, ATokenFileAuthenticatesAndItsAbsenceIsExit77) {
  const TempDir tmp;
  const fs::path store = make_store(tmp);
  testing::write_text(tmp / "token", "correct-horse-battery\n");
  fs::permissions(tmp / "token", fs::perms::owner_read | fs::perms::owner_write);
  ServeProcess server(tmp, store, "--token-file " + q(tmp / "token"));
  ASSERT_GT(server.port(), 0);
  const auto without = run_command(bin() + " query " + server.address() + " status");
  EXPECT_EQ(without.exit_code, 77);
  EXPECT_NE(without.err.find("UNAUTHENTICATED"), std::string::npos) << without.err;
  testing::write_text(tmp / "wrong", "horse\n");
  EXPECT_EQ(run_command(bin() + " query " + server.address() + " --token-file " + q(tmp / "wrong") + " status").exit_code, 77);
  const auto with = run_command(bin() + " query " + server.address() + " --token-file " + q(tmp / "token") + " status");
  EXPECT_EQ(with.exit_code, 0) << with.err;
  EXPECT_NE(with.out.find("36 of 36 pairs"), std::string::npos) << with.out;
}

/// A real pipeline: `generate` three chairs, `allpairs`, `blend` one pair into RESULTS/blends/.
fs::path make_blend_store(const TempDir& tmp) {
  const fs::path col = tmp / "col", results = tmp / "results";
  const auto gen = run_command(bin() + " generate --category chair --count 3 --seed 2026 --out " + q(col));
  EXPECT_EQ(gen.exit_code, 0) << gen.err;
  const auto all = run_command(bin() + " allpairs --collection " + q(col) + " --out " + q(results));
  EXPECT_EQ(all.exit_code, 0) << all.err;
  const auto blend =
      run_command(bin() + " blend " + q(col / "chair" / "chair_000.xml") + " " + q(col / "chair" / "chair_001.xml") +
                  " --paths 3 --inbetweens 4 --out " + q(results / "blends" / "c01"));
  EXPECT_EQ(blend.exit_code, 0) << blend.err;
  return results;
}

TEST(QueryCommand, InBetweenIsBlendAtsAndMeshesArriveWhole) {
  const TempDir tmp;
  const fs::path results = make_blend_store(tmp);
  const fs::path chairs = tmp / "col" / "chair";
  ServeProcess server(tmp, results, "");
  ASSERT_GT(server.port(), 0);
  const std::string query = bin() + " query " + server.address() + " ";
  // Live: byte for byte what blend-at writes from the shape files (the store's correspondence is
  // the one GeoTopo gives the pair).
  const auto live = run_command(query + "inbetween chair_000 chair_001 --t 0.4 --out " + q(tmp / "live.json"));
  ASSERT_EQ(live.exit_code, 0) << live.err;
  const auto at = run_command(bin() + " blend-at " + q(chairs / "chair_000.xml") + " " + q(chairs / "chair_001.xml") +
                              " --t 0.4 --out " + q(tmp / "at.json"));
  ASSERT_EQ(at.exit_code, 0) << at.err;
  EXPECT_EQ(testing::read_text(tmp / "live.json"), testing::read_text(tmp / "at.json"));
  const auto xml = run_command(query + "inbetween chair_000 chair_001 --t 0.4 --out " + q(tmp / "live.xml"));
  ASSERT_EQ(xml.exit_code, 0) << xml.err;
  EXPECT_NE(testing::read_text(tmp / "live.xml").find("<"), std::string::npos);
  // Meshes: the live one at t = 0.4 (parts reconstructed mid-blend) and a stored one.
  const auto obj = run_command(query + "--timeout 120 inbetween chair_000 chair_001 --t 0.4 --out " + q(tmp / "live.obj"));
  ASSERT_EQ(obj.exit_code, 0) << obj.err;
  const std::string obj_text = testing::read_text(tmp / "live.obj");
  EXPECT_NE(obj_text.find("\nv "), std::string::npos);
  EXPECT_NE(obj_text.find("\nf "), std::string::npos);
  const auto paths = run_command(bin() + " --json query " + server.address() + " blend-paths chair_000 chair_001");
  ASSERT_EQ(paths.exit_code, 0) << paths.err;
  const auto p = nlohmann::json::parse(paths.out);
  ASSERT_EQ(p["paths"].size(), 3u);
  const int best = p["paths"][0]["path"].get<int>();
  const std::string stored = "inbetween chair_000 chair_001 --path " + std::to_string(best) + " --index 1 --out ";
  const auto ply = run_command(query + "--timeout 120 " + stored + q(tmp / "stored.ply"));
  ASSERT_EQ(ply.exit_code, 0) << ply.err;
  EXPECT_EQ(testing::read_text(tmp / "stored.ply").rfind("ply\n", 0), 0u);
  const auto graph = run_command(query + stored + q(tmp / "stored.json"));
  ASSERT_EQ(graph.exit_code, 0) << graph.err;
  const auto shown = run_command(bin() + " blend-show " + q(results / "blends" / "c01") + " --path " + std::to_string(best) +
                                 " --index 1 --out " + q(tmp / "shown.json"));
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_EQ(nlohmann::json::parse(testing::read_text(tmp / "stored.json"))["parts"],
            nlohmann::json::parse(testing::read_text(tmp / "shown.json"))["parts"]);
  // Errors: t outside [0, 1] is a usage error; a pair without a run is NOT_FOUND (exit 65).
  EXPECT_EQ(run_command(query + "inbetween chair_000 chair_001 --t 1.5").exit_code, 64);
  const auto none = run_command(query + "blend-paths chair_000 chair_002");
  EXPECT_EQ(none.exit_code, 65);
  EXPECT_NE(none.err.find("NOT_FOUND"), std::string::npos) << none.err;
}

TEST(BenchServe, PacedClientsOfferNoMoreThanTheRateAndTheServerAtAnAddressIsMeasured) {
  const TempDir tmp;
  const fs::path store = make_store(tmp);
  ServeProcess server(tmp, store, "");
  ASSERT_GT(server.port(), 0);
  const std::string bench = bin() + " --json bench serve " + q(store) + " --address " + server.address() + " --server-pid " +
                            std::to_string(server.pid()) + " --clients 4 --seconds 0.5 --rpcs GetDistance";
  const auto paced = run_command(bench + " --rate 200");
  ASSERT_EQ(paced.exit_code, 0) << paced.err;
  const auto p = nlohmann::json::parse(paced.out);
  EXPECT_EQ(p["offered_calls_per_second"].get<double>(), 200.0);
  ASSERT_EQ(p["rows"].size(), 1u);
  const auto& row = p["rows"][0];
  EXPECT_EQ(row["errors"].get<int>(), 0);
  // At most the calls due by the window's end: 200/s over the 0.3 s warm-up (a backlog of it may be
  // caught up late) and the window, plus one per client. A closed loop of 4 clients makes thousands.
  const double window = row["seconds"].get<double>();
  EXPECT_GT(row["calls"].get<double>(), 0.0);
  EXPECT_LE(row["calls"].get<double>(), 200.0 * (0.3 + window) + 4);
  ASSERT_TRUE(row["server_cpu_us_per_call"].is_number()) << paced.out;
  EXPECT_GT(row["server_cpu_us_per_call"].get<double>(), 0.0);
  // Closed loop: no rate offered; the same server measured.
  const auto closed = run_command(bench);
  ASSERT_EQ(closed.exit_code, 0) << closed.err;
  const auto c = nlohmann::json::parse(closed.out);
  EXPECT_TRUE(c["offered_calls_per_second"].is_null());
  EXPECT_EQ(c["rows"][0]["errors"].get<int>(), 0);
  EXPECT_TRUE(c["rows"][0]["server_cpu_us_per_call"].is_number());
  // --server-pid names the process behind --address; alone it is a usage error.
  EXPECT_EQ(run_command(bin() + " bench serve " + q(store) + " --server-pid 1").exit_code, 64);
}

}  // namespace
}  // namespace topomorph
