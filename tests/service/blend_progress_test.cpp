// SPDX-License-Identifier: GPL-3.0-or-later
// The query service serving a blend run while a real `topomorph blends` process writes it (issue
// 13): every answer is one of some committed state (the paths it lists and the in-betweens it
// returns are what the finished blends.h5 says for them, ranked as it ranks them), counts never go
// down, uncommitted paths never appear, the run switches to blends.h5 once published, and the
// writer's blends.h5 is byte for byte the one of a run nobody read, with `store check` consistent;
// and a writer killed mid-run leaves a run served from its batches until `--resume` publishes it,
// with the same in-betweens and meshes.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "engine/service/client_channel.h"
#include "engine/service/query_server.h"
#include "storage/blend_reader.h"
#include "storage/native_graph.h"
#include "storage/result_schema.h"
#include "tests/support/temp_dir.h"
#include "topomorph/v1/query_service.grpc.pb.h"

namespace topomorph {
namespace {

namespace fs = std::filesystem;
using engine::QueryServer;
using testing::run_command;
using testing::TempDir;
using Stub = v1::QueryService::Stub;

constexpr std::uint32_t kShapes = 4;  // chair_000 .. chair_003: 6 pairs
constexpr std::uint32_t kPaths = 60;
constexpr std::uint32_t kInBetweens = 4;

std::string bin() { return TOPOMORPH_BINARY; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
std::string shape(std::uint32_t i) { return fmt::format("chair_{:03d}", i); }

std::string blends_command(const fs::path& results, const std::string& run, const std::string& extra) {
  return fmt::format("{} blends {} --pairs all --paths {} --inbetweens {} --threads 1 --run {} {}", bin(), q(results), kPaths,
                     kInBetweens, run, extra);
}

/// A `topomorph blends` process writing RESULTS/blends/<run>; waited for by finish().
class Writer {
 public:
  Writer(const TempDir& tmp, const fs::path& results, const std::string& run, int batch_paths = 2) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string command = "exec " + blends_command(results, run, fmt::format("--batch-paths {}", batch_paths)) + " >" +
                                  q(tmp / "writer.out") + " 2>" + q(tmp / "writer.err");
      ::execl("/bin/sh", "sh", "-c", command.c_str(), nullptr);
      ::_exit(127);
    }
  }
  ~Writer() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  [[nodiscard]] bool running() {
    if (done_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
    done_ = true;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return false;
  }
  /// kill -9, as a crash or an out-of-memory kill would.
  void kill() {
    if (done_) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    done_ = true;
  }
  /// Exit status (-1 when killed or not done within 120 s).
  int finish() {
    for (int k = 0; k < 12000 && running(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return done_ ? exit_code_ : -1;
  }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
  int exit_code_ = -1;
};

v1::ShapeSelector named(const std::string& name) {
  v1::ShapeSelector s;
  s.set_name(name);
  return s;
}

/// One answer seen while the writer ran: a pair's listed paths (best first) and their facts, and
/// one stored in-between of the best path.
struct Seen {
  std::uint32_t source = 0, target = 0;
  std::vector<std::uint32_t> order;
  std::map<std::uint32_t, std::pair<double, std::uint32_t>> facts;   ///< path → (score, in-between count)
  std::map<std::uint32_t, std::array<double, 3>> deviations;         ///< path → its three filter deviations
  std::optional<std::pair<std::uint32_t, std::uint32_t>> inbetween;  ///< (path, index)
  double t = 0.0;
  std::string graph_json;
};

/// `generate` kShapes chairs and `allpairs` them into TMP/results.
fs::path make_results(const TempDir& tmp) {
  const fs::path col = tmp / "col", results = tmp / "results";
  const auto gen =
      run_command(fmt::format("{} generate --category chair --count {} --seed 2026 --out {}", bin(), kShapes, q(col)));
  EXPECT_EQ(gen.exit_code, 0) << gen.err;
  const auto all = run_command(bin() + " allpairs --collection " + q(col) + " --out " + q(results));
  EXPECT_EQ(all.exit_code, 0) << all.err;
  return results;
}

TEST(BlendRunsWhileWriting, EveryAnswerIsACommittedStateAndTheWriterIsUnaffected) {
  const TempDir tmp;
  const fs::path results = make_results(tmp);
  ASSERT_FALSE(::testing::Test::HasFailure());

  QueryServer::Options options;
  options.listen = "127.0.0.1:0";
  options.refresh_interval = std::chrono::milliseconds(20);
  auto server = QueryServer::start(results, options);
  const auto channel = engine::connect_channel("127.0.0.1:" + std::to_string(server->port()), {});

  Writer writer(tmp, results, "w");
  std::atomic<bool> stop{false};
  std::mutex seen_mutex;
  std::vector<Seen> seen;
  std::atomic<std::uint64_t> partial_answers{0};  // answers while 0 < committed < total
  std::atomic<std::uint64_t> went_down{0}, bad_status{0};
  // Clients: each loops over the pairs, checking what counts alone can be checked now and keeping
  // the rest for comparison with the finished blends.h5.
  const auto client = [&](std::uint32_t first) {
    auto stub = v1::QueryService::NewStub(channel);
    std::uint64_t last_committed = 0;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::set<std::uint32_t>> listed;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // what `--pairs all` blends: i -> j, i < j
    for (std::uint32_t i = 0; i < kShapes; ++i)
      for (std::uint32_t j = i + 1; j < kShapes; ++j) pairs.emplace_back(i, j);
    for (std::uint32_t round = first; !stop.load(); ++round) {
      const auto [a, b] = pairs[round % pairs.size()];
      {
        grpc::ClientContext context;
        v1::RunList runs;
        if (!stub->ListRuns(&context, v1::ListRunsRequest{}, &runs).ok()) ++bad_status;
        for (const v1::RunSummary& r : runs.runs())
          if (r.kind() == "blends" && r.name() == "w") {
            if (r.tasks_committed() < last_committed || r.tasks_total() != kPaths * kShapes * (kShapes - 1) / 2) ++went_down;
            last_committed = r.tasks_committed();
            if (r.tasks_committed() > 0 && r.tasks_committed() < r.tasks_total()) {
              ++partial_answers;
              if (!r.still_writing()) ++bad_status;
            }
          }
      }
      v1::ListBlendPathsRequest request;
      *request.mutable_a() = named(shape(a));
      *request.mutable_b() = named(shape(b));
      v1::BlendPaths paths;
      grpc::ClientContext context;
      const grpc::Status status = stub->ListBlendPaths(&context, request, &paths);
      if (!status.ok()) {
        // Before the run's manifest is written there is no run at all.
        if (status.error_code() != grpc::StatusCode::FAILED_PRECONDITION) ++bad_status;
        continue;
      }
      Seen s;
      s.source = a;
      s.target = b;
      std::set<std::uint32_t> now;
      for (const v1::BlendPath& p : paths.paths()) {
        s.order.push_back(p.index());
        s.facts[p.index()] = {p.score(), p.inbetween_count()};
        if (p.deviations_size() != 3) ++bad_status;
        for (int k = 0; k < 3 && k < p.deviations_size(); ++k)
          s.deviations[p.index()][static_cast<std::size_t>(k)] = p.deviations(k).deviation();
        now.insert(p.index());
      }
      std::set<std::uint32_t>& before = listed[{a, b}];
      if (!std::includes(now.begin(), now.end(), before.begin(), before.end())) ++went_down;
      before = now;
      for (const v1::BlendPath& p : paths.paths())
        if (p.inbetween_count() > 0) {
          v1::GetInBetweenRequest ir;
          *ir.mutable_a() = named(shape(a));
          *ir.mutable_b() = named(shape(b));
          ir.set_path(p.index());
          ir.set_index(round % kInBetweens);
          v1::InBetween ib;
          grpc::ClientContext ic;
          const grpc::Status is = stub->GetInBetween(&ic, ir, &ib);
          if (is.ok()) {
            s.inbetween = std::pair{p.index(), ir.index()};
            s.t = ib.t();
            s.graph_json = ib.graph_json();
          } else if (is.error_code() != grpc::StatusCode::NOT_FOUND) {
            ++bad_status;  // NOT_FOUND: that index was rejected by the filters
          }
          break;
        }
      std::lock_guard lock(seen_mutex);
      seen.push_back(std::move(s));
    }
  };
  std::vector<std::thread> clients;
  for (std::uint32_t c = 0; c < 3; ++c) clients.emplace_back(client, c * 5);
  const int writer_exit = writer.finish();
  stop = true;
  for (std::thread& t : clients) t.join();
  ASSERT_EQ(writer_exit, 0) << testing::read_text(tmp / "writer.err");
  EXPECT_EQ(went_down.load(), 0u);
  EXPECT_EQ(bad_status.load(), 0u);
  EXPECT_GT(partial_answers.load(), 0u) << "no answer saw the run part-written";

  // Every answer against the finished file: the listed paths are committed ones, with the facts
  // and the in-between graphs the file has, and ranked as the file ranks them.
  const fs::path run_dir = results / "blends" / "w";
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::unique_ptr<storage::BlendReader>> readers;
  std::size_t partial_lists = 0, graphs = 0;
  for (const Seen& s : seen) {
    auto& reader = readers[{s.source, s.target}];
    if (!reader)
      reader = std::make_unique<storage::BlendReader>(storage::BlendReader::open(run_dir, shape(s.source), shape(s.target)));
    ASSERT_EQ(reader->ranking().size(), kPaths);
    if (s.order.size() < kPaths) ++partial_lists;
    std::vector<std::uint32_t> expected;
    for (std::uint32_t p : reader->ranking())
      if (s.facts.count(p) != 0) expected.push_back(p);
    EXPECT_EQ(s.order, expected) << shape(s.source) << " -> " << shape(s.target);
    for (const auto& [p, fact] : s.facts) {
      EXPECT_EQ(fact.first, reader->paths()[p].score) << "path " << p;
      const auto kept = reader->inbetweens(p);
      EXPECT_EQ(fact.second, kept.size()) << "path " << p;
      std::array<double, 3> most{0.0, 0.0, 0.0};
      for (const auto& ib : kept) {
        most[0] = std::max(most[0], ib.scores.global_symmetry);
        most[1] = std::max(most[1], ib.scores.group_symmetry);
        most[2] = std::max(most[2], ib.scores.contact);
      }
      EXPECT_EQ(s.deviations.at(p), most) << "path " << p;
    }
    if (s.inbetween) {
      ++graphs;
      const auto [p, i] = *s.inbetween;
      EXPECT_EQ(s.t, reader->inbetween_info(p, i).t);
      EXPECT_EQ(s.graph_json, storage::format_native_graph(reader->read_inbetween(p, i)));
    }
  }
  EXPECT_GT(partial_lists, 0u) << "no ListBlendPaths answer saw a pair part-written";
  EXPECT_GT(graphs, 0u);

  // Published: served from blends.h5 now, complete.
  v1::RunList runs;
  for (int k = 0; k < 250; ++k) {
    grpc::ClientContext context;
    ASSERT_TRUE(v1::QueryService::NewStub(channel)->ListRuns(&context, v1::ListRunsRequest{}, &runs).ok());
    if (runs.runs_size() == 2 && !runs.runs(1).still_writing()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(runs.runs_size(), 2);
  EXPECT_FALSE(runs.runs(1).still_writing());
  EXPECT_EQ(runs.runs(1).tasks_committed(), runs.runs(1).tasks_total());

  // The writer is unaffected: its file is byte for byte the one of a run nobody read (the bytes
  // depend only on the pairs and the parameters), and the store checks consistent.
  server.reset();
  const auto ref = run_command(blends_command(results, "ref", ""));
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  EXPECT_EQ(testing::read_text(run_dir / storage::schema::kBlendsFile),
            testing::read_text(results / "blends" / "ref" / storage::schema::kBlendsFile));
  const auto check = run_command(bin() + " store check " + q(results));
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("blend run w: consistent"), std::string::npos) << check.out;
}

/// Whole lines of a file (0 when absent).
std::size_t whole_lines(const fs::path& path) {
  std::ifstream in(path);
  return static_cast<std::size_t>(std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n'));
}

/// The stored mesh (OBJ) of in-between `index` of `path` of chair_000 -> chair_001, or the status.
std::pair<grpc::Status, std::string> stored_mesh(Stub& stub, std::uint32_t path, std::uint32_t index) {
  v1::GetMeshRequest request;
  *request.mutable_stored()->mutable_a() = named(shape(0));
  *request.mutable_stored()->mutable_b() = named(shape(1));
  request.mutable_stored()->set_path(path);
  request.mutable_stored()->set_index(index);
  request.set_format(v1::MESH_FORMAT_OBJ);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  auto reader = stub.GetMesh(&context, request);
  std::string bytes;
  v1::MeshChunk chunk;
  while (reader->Read(&chunk)) bytes += chunk.data();
  return {reader->Finish(), bytes};
}

TEST(BlendRunsWhileWriting, AKilledRunIsServedFromItsBatchesUntilItsResumePublishesTheSameAnswers) {
  const TempDir tmp;
  const fs::path results = make_results(tmp);
  ASSERT_FALSE(::testing::Test::HasFailure());
  const fs::path journal = results / "blends" / "k" / storage::schema::kJournalFile;
  {
    Writer writer(tmp, results, "k", 1);
    // kill -9 once a few batches are journaled (at most 1 path each).
    for (int k = 0; k < 6000 && writer.running(); ++k) {
      if (whole_lines(journal) >= 8) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(writer.running()) << "the writer finished before it could be killed";
    writer.kill();
  }
  ASSERT_FALSE(fs::exists(results / "blends" / "k" / storage::schema::kBlendsFile));

  QueryServer::Options options;
  options.listen = "127.0.0.1:0";
  options.refresh_interval = std::chrono::milliseconds(20);
  const auto server = QueryServer::start(results, options);
  auto stub = v1::QueryService::NewStub(engine::connect_channel("127.0.0.1:" + std::to_string(server->port()), {}));
  v1::StoreStatus status;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub->GetStoreStatus(&context, v1::GetStoreStatusRequest{}, &status).ok());
  }
  ASSERT_EQ(status.blend_runs_size(), 1);
  const std::uint64_t committed = status.blend_runs(0).tasks_committed();
  EXPECT_GE(committed, 8u);
  EXPECT_LT(committed, status.blend_runs(0).tasks_total());
  EXPECT_TRUE(status.blend_runs(0).still_writing());

  // The stopped run's committed paths of chair_000 -> chair_001 (the first pair: it is blended first).
  v1::ListBlendPathsRequest lr;
  *lr.mutable_a() = named(shape(0));
  *lr.mutable_b() = named(shape(1));
  v1::BlendPaths before;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub->ListBlendPaths(&context, lr, &before).ok());
  }
  ASSERT_GT(before.paths_size(), 0);
  ASSERT_LT(before.paths_size(), static_cast<int>(kPaths));
  const v1::BlendPath best = before.paths(0);
  ASSERT_GT(best.inbetween_count(), 0u);
  v1::GetInBetweenRequest ir;
  *ir.mutable_a() = named(shape(0));
  *ir.mutable_b() = named(shape(1));
  ir.set_path(best.index());
  ir.set_index(0);
  v1::InBetween ib_before;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub->GetInBetween(&context, ir, &ib_before).ok());
  }
  const auto [mesh_status, mesh_before] = stored_mesh(*stub, best.index(), 0);
  ASSERT_TRUE(mesh_status.ok()) << mesh_status.error_message();
  EXPECT_NE(mesh_before.find("\nf "), std::string::npos);
  // A path not committed is not found, as a path not computed is.
  std::set<std::uint32_t> listed;
  for (const v1::BlendPath& p : before.paths()) listed.insert(p.index());
  std::uint32_t missing = 0;
  while (listed.count(missing) != 0) ++missing;
  ir.set_path(missing);
  {
    v1::InBetween none;
    grpc::ClientContext context;
    EXPECT_EQ(stub->GetInBetween(&context, ir, &none).error_code(), grpc::StatusCode::NOT_FOUND);
  }
  ir.set_path(best.index());

  // Resumed to the end: served from blends.h5, with the same answers for what was committed.
  const auto resume = run_command(blends_command(results, "k", "--resume"));
  ASSERT_EQ(resume.exit_code, 0) << resume.err;
  for (int k = 0; k < 500; ++k) {
    grpc::ClientContext context;
    ASSERT_TRUE(stub->GetStoreStatus(&context, v1::GetStoreStatusRequest{}, &status).ok());
    if (status.blend_runs_size() == 1 && !status.blend_runs(0).still_writing()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(status.blend_runs_size(), 1);
  EXPECT_FALSE(status.blend_runs(0).still_writing());
  v1::BlendPaths after;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub->ListBlendPaths(&context, lr, &after).ok());
  }
  EXPECT_EQ(after.paths_size(), static_cast<int>(kPaths));
  for (const v1::BlendPath& p : after.paths())
    if (p.index() == best.index()) {
      EXPECT_EQ(p.score(), best.score());
      EXPECT_EQ(p.inbetween_count(), best.inbetween_count());
    }
  v1::InBetween ib_after;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub->GetInBetween(&context, ir, &ib_after).ok());
  }
  EXPECT_EQ(ib_after.graph_json(), ib_before.graph_json());
  EXPECT_EQ(ib_after.t(), ib_before.t());
  const auto [after_status, mesh_after] = stored_mesh(*stub, best.index(), 0);
  ASSERT_TRUE(after_status.ok()) << after_status.error_message();
  EXPECT_EQ(mesh_after, mesh_before);
}

}  // namespace
}  // namespace topomorph
