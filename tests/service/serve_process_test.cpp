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
  for (const char* json : {"", "--json "}) {
    const auto via_server = run_command(bin() + " " + json + "query " + server.address() + " nearest shape3 -k 4");
    // The service serves the store's own distance (the GeoTopo energy): `store nearest --distance energy`.
    const auto direct = run_command(bin() + " " + json + "store nearest " + q(store) + " shape3 -k 4 --distance energy");
    ASSERT_EQ(via_server.exit_code, 0) << via_server.err;
    ASSERT_EQ(direct.exit_code, 0) << direct.err;
    EXPECT_EQ(via_server.out, direct.out);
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

}  // namespace
}  // namespace topomorph
