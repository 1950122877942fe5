// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the query service's blending RPCs through the generated C++ stubs against a real server
// on an ephemeral loopback port: live in-betweens (equal to blend-at's default schedule on the
// stored shapes and correspondence), stored blend runs under RESULTS/blends/ (paths, in-betweens, a
// run published while serving), their error codes, and the stored correspondence read back.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "core/blend/blend_order.h"
#include "core/blend/blend_path.h"
#include "core/blend/inbetween.h"
#include "core/blend/sample_blend_paths.h"
#include "core/common/pair_index.h"
#include "engine/service/client_channel.h"
#include "engine/service/live_blends.h"
#include "engine/service/query_server.h"
#include "storage/allpairs_store.h"
#include "storage/blend_reader.h"
#include "storage/blend_store.h"
#include "storage/native_graph.h"
#include "tests/support/graph_builders.h"
#include "tests/support/store_fixtures.h"
#include "tests/support/temp_dir.h"
#include "topomorph/v1/query_service.grpc.pb.h"

namespace topomorph {
namespace {

namespace fs = std::filesystem;
using engine::QueryServer;
using testing::TempDir;
using Stub = v1::QueryService::Stub;

constexpr std::uint32_t kShapes = 4;  // shape0 table, shape1 chair, shape2 table, shape3 chair

/// A store of kShapes fixture shapes with the first `committed` canonical pairs (fixture_pair: pair
/// (1, 3) failed, the others match part k of the lower id to part k + 1 of the higher, k < 3).
fs::path make_store(const TempDir& tmp, std::uint64_t committed) {
  const fs::path dir = tmp / "store";
  auto store = storage::AllPairsStore::open(dir, testing::small_manifest(kShapes, "baseline", 3), false);
  const auto all = testing::fixture_pairs(kShapes);
  store.commit_records({all.begin(), all.begin() + static_cast<std::ptrdiff_t>(committed)});
  return dir;
}

StructureGraph shape_graph(std::uint32_t i) {
  StructureGraph g = i % 2 == 0 ? testing::simple_table() : testing::simple_chair();
  g.name = "shape" + std::to_string(i);
  return g;
}

/// The fixture's correspondence of from → to, written out by hand (not read from the store).
Correspondence fixture_correspondence(std::uint32_t from, std::uint32_t to) {
  Correspondence c;
  for (std::size_t k = 0; k < 3; ++k) {
    const PartId low(k), high(k + 1);
    c.matches.push_back(from < to ? PartMatch{{low}, {high}} : PartMatch{{high}, {low}});
  }
  return c;
}

struct Served {
  std::unique_ptr<QueryServer> server;
  std::unique_ptr<Stub> stub;
  explicit Served(const fs::path& store, std::size_t live_slots = 0) {
    QueryServer::Options options;
    options.listen = "127.0.0.1:0";
    options.live_slots = live_slots;
    options.refresh_interval = std::chrono::milliseconds(20);
    server = QueryServer::start(store, options);
    stub = v1::QueryService::NewStub(engine::connect_channel("127.0.0.1:" + std::to_string(server->port()), {}));
  }
  template <class Request, class Response, class Method>
  grpc::Status call(Method method, const Request& request, Response& response) const {
    grpc::ClientContext context;
    return ((*stub).*method)(&context, request, &response);
  }
};

v1::ShapeSelector by_id(std::uint32_t id) {
  v1::ShapeSelector s;
  s.set_id(id);
  return s;
}

v1::LiveInBetweenRequest live_request(std::uint32_t a, std::uint32_t b, double t) {
  v1::LiveInBetweenRequest r;
  *r.mutable_a() = by_id(a);
  *r.mutable_b() = by_id(b);
  r.set_t(t);
  return r;
}

std::string expected_live(std::uint32_t a, std::uint32_t b, double t) {
  const auto plan = prepare_blend(shape_graph(a), shape_graph(b), fixture_correspondence(a, b));
  InBetween ib = evaluate_inbetween(*plan, default_blend_order(*plan), t);
  ib.graph.name = "shape" + std::to_string(a) + "-shape" + std::to_string(b) + "-t" + fmt::format("{}", t);
  return storage::format_native_graph(ib.graph);
}

TEST(LiveInBetween, EqualsBlendAtOnTheStoredShapesAndCorrespondence) {
  const TempDir tmp;
  const Served s(make_store(tmp, 6));
  for (const auto& [a, b] : {std::pair{0u, 1u}, std::pair{1u, 0u}, std::pair{2u, 1u}, std::pair{0u, 2u}})
    for (const double t : {0.0, 0.25, 0.5, 1.0}) {
      v1::InBetween ib;
      const grpc::Status st = s.call(&Stub::LiveInBetween, live_request(a, b, t), ib);
      ASSERT_TRUE(st.ok()) << a << " -> " << b << " t " << t << ": " << st.error_message();
      EXPECT_EQ(ib.source().id(), a);
      EXPECT_EQ(ib.target().id(), b);
      EXPECT_EQ(ib.t(), t);
      EXPECT_EQ(ib.graph_json(), expected_live(a, b, t)) << a << " -> " << b << " t " << t;
      EXPECT_EQ(ib.part_count(), storage::parse_native_graph(ib.graph_json(), "answer").part_count());
    }
}

TEST(LiveInBetween, NamesTAndTheFieldsAndPairsItCannotBlend) {
  const TempDir tmp;
  const Served s(make_store(tmp, 4));  // (0,1) (0,2) (0,3) (1,2) committed; (1,3) (2,3) pending
  v1::InBetween ib;
  for (const double t : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    const grpc::Status st = s.call(&Stub::LiveInBetween, live_request(0, 1, t), ib);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(st.error_message().rfind("t: ", 0), 0u) << st.error_message();
  }
  grpc::Status st = s.call(&Stub::LiveInBetween, live_request(1, 1, 0.5), ib);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(st.error_message().rfind("b: ", 0), 0u) << st.error_message();
  v1::LiveInBetweenRequest missing;
  *missing.mutable_b() = by_id(1);
  st = s.call(&Stub::LiveInBetween, missing, ib);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(st.error_message().rfind("a: ", 0), 0u) << st.error_message();
  st = s.call(&Stub::LiveInBetween, live_request(9, 1, 0.5), ib);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  st = s.call(&Stub::LiveInBetween, live_request(2, 3, 0.5), ib);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(st.error_message().find("not committed"), std::string::npos) << st.error_message();
  EXPECT_NE(st.error_message().find("shape2 -> shape3"), std::string::npos) << st.error_message();

  const TempDir tmp2;
  const Served all(make_store(tmp2, 6));
  st = all.call(&Stub::LiveInBetween, live_request(3, 1, 0.5), ib);  // (1, 3) failed
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(st.error_message().find("failed"), std::string::npos) << st.error_message();
}

TEST(LiveInBetween, ConcurrentCallersOfOnePairGetOneAnswer) {
  const TempDir tmp;
  const fs::path store = make_store(tmp, 6);
  const std::string want = expected_live(1, 2, 0.4);
  // One computing at a time (15 waiting, no deadline), two, and no limit.
  for (const std::size_t slots : {std::size_t{1}, std::size_t{2}, std::size_t{0}}) {
    const Served s(store, slots);
    std::vector<std::thread> clients;
    std::atomic<int> right{0};
    for (int c = 0; c < 16; ++c)
      clients.emplace_back([&] {
        v1::InBetween ib;
        if (s.call(&Stub::LiveInBetween, live_request(1, 2, 0.4), ib).ok() && ib.graph_json() == want) ++right;
      });
    for (auto& c : clients) c.join();
    EXPECT_EQ(right.load(), 16) << slots << " slots";
  }
}

TEST(RecordCorrespondence, KeepsCutPiecesOnTheManySideInBothDirections) {
  using storage::schema::MatchKind;
  storage::PairRecord r;
  r.source = 2;
  r.target = 5;
  r.ok = true;
  const auto split = static_cast<std::uint8_t>(MatchKind::Split);
  const auto one = static_cast<std::uint8_t>(MatchKind::OneToOne);
  const auto nothing = static_cast<std::uint8_t>(MatchKind::ToNothing);
  r.part_pairs = {{0, 0, 3, split, 0, 2, 1},
                  {0, 0, 1, split, 0, 2, 0},
                  {1, 4, 0, one, 1, 0, storage::schema::kNoPiece},
                  {2, 5, storage::schema::kNoPart, nothing, 0, 0, storage::schema::kNoPiece}};
  const Correspondence forward = engine::record_correspondence(r, 2);
  ASSERT_EQ(forward.matches.size(), 2u);  // the match to nothing leaves part 5 unmatched
  EXPECT_EQ(forward.matches[0].source, (std::vector<PartId>{PartId(0)}));
  EXPECT_EQ(forward.matches[0].target, (std::vector<PartId>{PartId(3), PartId(1)}));
  EXPECT_EQ(forward.matches[0].split, SplitForm::Cut);
  EXPECT_EQ(forward.matches[0].pieces, (std::vector<std::uint16_t>{1, 0}));
  EXPECT_EQ(forward.matches[1].origin, MatchOrigin::Coverage);
  const Correspondence backward = engine::record_correspondence(r, 5);
  ASSERT_EQ(backward.matches.size(), 2u);
  EXPECT_EQ(backward.matches[0].source, (std::vector<PartId>{PartId(3), PartId(1)}));
  EXPECT_EQ(backward.matches[0].target, (std::vector<PartId>{PartId(0)}));
  EXPECT_EQ(backward.matches[0].pieces, (std::vector<std::uint16_t>{1, 0}));
  EXPECT_EQ(backward.matches[1].source, (std::vector<PartId>{PartId(0)}));
  EXPECT_EQ(backward.matches[1].target, (std::vector<PartId>{PartId(4)}));
}

/// Writes a blend run of shape1 (chair) → shape0 (table) with the store's correspondence into
/// STORE/blends/<name>.
void write_blend_run(const fs::path& store, const std::string& name) {
  const StructureGraph source = shape_graph(1), target = shape_graph(0);
  const Correspondence c = fixture_correspondence(1, 0);
  const auto plan = prepare_blend(source, target, c);
  BlendOptions options{.paths = 4, .inbetweens = 5, .distinct = 2};
  options.describe = true;
  storage::BlendManifest m;
  storage::BlendPairManifest pair;
  pair.source = m.add_shape(source.name, "", storage::format_native_graph(source));
  pair.target = m.add_shape(target.name, "", storage::format_native_graph(target));
  pair.correspondence_origin = "test";
  pair.correspondence_json = storage::format_blend_correspondence(c, source, target);
  for (const AugmentedNode& n : plan->graph().nodes) pair.nodes.push_back(n.name);
  for (const BlendOp& op : plan->ops()) {
    storage::BlendManifestOp mo{to_string(op.kind), {}};
    for (BlendNodeId n : op.nodes) mo.nodes.push_back(n.value);
    pair.ops.push_back(mo);
  }
  m.pairs.push_back(std::move(pair));
  m.seed = 11;
  m.paths = 4;
  m.inbetweens = 5;
  m.distinct = 2;
  m.parameters = "blend.filter=1\n";
  storage::BlendStore run = storage::BlendStore::open(store / "blends" / name, m, false);
  std::vector<storage::TaskRecord> tasks;
  std::vector<BlendPath> paths;
  for (std::size_t p = 0; p < 4; ++p) {
    BlendPath path = blend_path(*plan, p, path_seed(11, p), options);
    tasks.push_back({p, storage::encode_blend_record(storage::make_blend_record(0, path)), 0.0});
    paths.push_back(std::move(path));
  }
  run.commit(std::move(tasks));
  storage::BlendSelection selection;
  for (std::size_t i : rank_paths(paths)) selection.ranking.push_back(static_cast<std::uint32_t>(i));
  run.consolidate([&](std::uint32_t, const std::vector<storage::BlendRecord>&) { return selection; });
}

v1::GetInBetweenRequest stored_request(std::uint32_t a, std::uint32_t b, std::uint32_t path, std::uint32_t index) {
  v1::GetInBetweenRequest r;
  *r.mutable_a() = by_id(a);
  *r.mutable_b() = by_id(b);
  r.set_path(path);
  r.set_index(index);
  return r;
}

TEST(BlendRuns, PathsAndInBetweensAreTheStoredOnes) {
  const TempDir tmp;
  const fs::path store = make_store(tmp, 6);
  write_blend_run(store, "chair-table");
  const storage::BlendReader reader = storage::BlendReader::open(store / "blends" / "chair-table");
  const Served s(store);

  v1::ListBlendPathsRequest lr;
  *lr.mutable_a() = by_id(1);
  *lr.mutable_b() = by_id(0);
  v1::BlendPaths paths;
  ASSERT_TRUE(s.call(&Stub::ListBlendPaths, lr, paths).ok());
  EXPECT_EQ(paths.source().name(), "shape1");
  EXPECT_EQ(paths.target().name(), "shape0");
  ASSERT_EQ(static_cast<std::size_t>(paths.paths_size()), reader.ranking().size());
  std::uint32_t some_path = 0, some_index = 0;
  bool found = false;
  for (int k = 0; k < paths.paths_size(); ++k) {
    const v1::BlendPath& p = paths.paths(k);
    EXPECT_EQ(p.index(), reader.ranking()[static_cast<std::size_t>(k)]);
    EXPECT_EQ(p.score(), reader.paths()[p.index()].score);
    const auto kept = reader.inbetweens(p.index());
    EXPECT_EQ(p.inbetween_count(), kept.size());
    double contact = 0.0;
    for (const auto& ib : kept) contact = std::max(contact, ib.scores.contact);
    ASSERT_EQ(p.deviations_size(), 3);
    EXPECT_EQ(p.deviations(2).filter(), "contact");
    EXPECT_EQ(p.deviations(2).deviation(), contact);
    if (!kept.empty() && !found) {
      some_path = p.index();
      some_index = kept.back().index;
      found = true;
    }
  }
  ASSERT_TRUE(found) << "the fixture run keeps no in-between";

  v1::InBetween ib;
  ASSERT_TRUE(s.call(&Stub::GetInBetween, stored_request(1, 0, some_path, some_index), ib).ok());
  EXPECT_EQ(ib.graph_json(), storage::format_native_graph(reader.read_inbetween(some_path, some_index)));
  EXPECT_EQ(ib.t(), reader.inbetween_info(some_path, some_index).t);
  EXPECT_EQ(ib.part_count(), reader.read_inbetween(some_path, some_index).part_count());

  grpc::Status st = s.call(&Stub::GetInBetween, stored_request(1, 0, 99, 0), ib);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(st.error_message().rfind("path: ", 0), 0u) << st.error_message();
  st = s.call(&Stub::GetInBetween, stored_request(1, 0, some_path, 999), ib);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND) << st.error_message();
  *lr.mutable_a() = by_id(0);
  *lr.mutable_b() = by_id(1);
  st = s.call(&Stub::ListBlendPaths, lr, paths);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(st.error_message().find("reverse"), std::string::npos) << st.error_message();
  *lr.mutable_b() = by_id(2);
  st = s.call(&Stub::ListBlendPaths, lr, paths);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(st.error_message().find("topomorph blends"), std::string::npos) << st.error_message();

  v1::RunList runs;
  ASSERT_TRUE(s.call(&Stub::ListRuns, v1::ListRunsRequest{}, runs).ok());
  ASSERT_EQ(runs.runs_size(), 2);
  EXPECT_EQ(runs.runs(1).kind(), "blends");
  EXPECT_EQ(runs.runs(1).name(), "chair-table");
  EXPECT_EQ(runs.runs(1).tasks_committed(), 4u);
  EXPECT_EQ(runs.runs(1).tasks_total(), 4u);
  EXPECT_FALSE(runs.runs(1).still_writing());
  EXPECT_EQ(runs.runs(1).served_by(0), "ListBlendPaths");
}

TEST(BlendRuns, ARunPublishedWhileServingIsServedWithoutARestart) {
  const TempDir tmp;
  const fs::path store = make_store(tmp, 6);
  const Served s(store);
  v1::ListBlendPathsRequest lr;
  *lr.mutable_a() = by_id(1);
  *lr.mutable_b() = by_id(0);
  v1::BlendPaths paths;
  const grpc::Status before = s.call(&Stub::ListBlendPaths, lr, paths);
  EXPECT_EQ(before.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(before.error_message().find("topomorph blends"), std::string::npos) << before.error_message();
  write_blend_run(store, "late");
  // The run is served from the moment its manifest is there: no path until its one batch of 4 is
  // committed, then all 4 (never a part of the batch), and the same once blends.h5 is published.
  grpc::Status after;
  for (int k = 0; k < 250; ++k) {
    after = s.call(&Stub::ListBlendPaths, lr, paths);
    if (after.ok()) {
      EXPECT_TRUE(paths.paths_size() == 0 || paths.paths_size() == 4) << paths.paths_size();
      v1::StoreStatus status;
      ASSERT_TRUE(s.call(&Stub::GetStoreStatus, v1::GetStoreStatusRequest{}, status).ok());
      if (paths.paths_size() == 4 && status.blend_runs_size() == 1 && !status.blend_runs(0).still_writing()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(after.ok()) << after.error_message();
  EXPECT_EQ(paths.paths_size(), 4);
  v1::StoreStatus status;
  ASSERT_TRUE(s.call(&Stub::GetStoreStatus, v1::GetStoreStatusRequest{}, status).ok());
  ASSERT_EQ(status.blend_runs_size(), 1);
  EXPECT_EQ(status.blend_runs(0).name(), "late");
  EXPECT_EQ(status.blend_runs(0).tasks_committed(), 4u);
  EXPECT_EQ(status.blend_runs(0).tasks_total(), 4u);
  EXPECT_FALSE(status.blend_runs(0).still_writing());
}

TEST(GetMesh, NamesWhatAMeshNeedsWhenTheServerLacksIt) {
  const TempDir tmp;
  const Served s(make_store(tmp, 6));  // the fixture manifest names shape files that do not exist
  const auto finish = [&](const v1::GetMeshRequest& request) {
    grpc::ClientContext context;
    auto reader = s.stub->GetMesh(&context, request);
    v1::MeshChunk chunk;
    EXPECT_FALSE(reader->Read(&chunk));
    return reader->Finish();
  };
  v1::GetMeshRequest request;
  *request.mutable_live() = live_request(0, 1, 0.5);
  EXPECT_EQ(finish(request).error_code(), grpc::StatusCode::INVALID_ARGUMENT);  // no format
  request.set_format(v1::MESH_FORMAT_PLY);
  grpc::Status st = finish(request);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(st.error_message().find("shape0"), std::string::npos) << st.error_message();
  EXPECT_EQ(st.error_message().find("/in/"), std::string::npos) << "a server path leaked: " << st.error_message();
  *request.mutable_live() = live_request(0, 1, 2.0);
  st = finish(request);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(st.error_message().rfind("t: ", 0), 0u) << st.error_message();
  *request.mutable_stored() = stored_request(1, 0, 0, 0);
  st = finish(request);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);  // no blend runs
  EXPECT_NE(st.error_message().find("topomorph blends"), std::string::npos) << st.error_message();
}

}  // namespace
}  // namespace topomorph
