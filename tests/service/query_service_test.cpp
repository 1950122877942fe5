// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of engine/service (the topomorph.v1 query service): a real server on an ephemeral loopback
// port, called through the generated C++ stubs — every RPC and error code, bearer-token
// authentication, TLS with a certificate made by openssl at test time, deadlines, and 32 parallel
// clients while a writer commits batches (every answer consistent with some committed state).
#include "engine/service/query_service.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "core/collection/nearest_shapes.h"
#include "core/common/errors.h"
#include "core/common/pair_index.h"
#include "engine/service/client_channel.h"
#include "engine/service/query_server.h"
#include "storage/allpairs_store.h"
#include "storage/analysis_store.h"
#include "storage/file_util.h"
#include "storage/store_reader.h"
#include "tests/support/store_fixtures.h"
#include "tests/support/temp_dir.h"
#include "topomorph/v1/query_service.grpc.pb.h"

namespace topomorph {
namespace {

namespace fs = std::filesystem;
using engine::ClientOptions;
using engine::QueryServer;
using storage::AllPairsStore;
using testing::fixture_pair;
using testing::fixture_pairs;
using testing::TempDir;

constexpr std::uint32_t kShapes = 8;

/// A store of kShapes shapes with the first `committed` canonical pairs, in batches of 7.
fs::path make_store(const TempDir& tmp, std::uint64_t committed, bool consolidate) {
  const fs::path dir = tmp / "store";
  auto store = AllPairsStore::open(dir, testing::small_manifest(kShapes, "baseline", 3), false);
  const auto all = fixture_pairs(kShapes);
  for (std::uint64_t k = 0; k < committed; k += 7)
    store.commit_records({all.begin() + static_cast<std::ptrdiff_t>(k),
                          all.begin() + static_cast<std::ptrdiff_t>(std::min<std::uint64_t>(k + 7, committed))});
  if (consolidate) store.consolidate({});
  return dir;
}

/// A running server and a stub talking to it.
struct Served {
  std::unique_ptr<QueryServer> server;
  std::string address;
  ClientOptions client;
  std::unique_ptr<v1::QueryService::Stub> stub;

  explicit Served(const fs::path& store, QueryServer::Options options = {}, ClientOptions c = {}) : client(std::move(c)) {
    if (options.listen == QueryServer::Options{}.listen) options.listen = "127.0.0.1:0";
    server = QueryServer::start(store, options);
    address = (options.tls_cert_pem.empty() ? "127.0.0.1:" : "localhost:") + std::to_string(server->port());
    stub = v1::QueryService::NewStub(engine::connect_channel(address, client));
  }

  template <class Request, class Response, class Method>
  grpc::Status call(Method method, const Request& request, Response& response) const {
    grpc::ClientContext context;
    engine::prepare_call(context, client);
    return ((*stub).*method)(&context, request, &response);
  }
};

v1::ShapeSelector by_name(const std::string& name) {
  v1::ShapeSelector s;
  s.set_name(name);
  return s;
}

v1::ShapeSelector by_id(std::uint32_t id) {
  v1::ShapeSelector s;
  s.set_id(id);
  return s;
}

v1::GetCorrespondenceRequest pair_request(const v1::ShapeSelector& a, const v1::ShapeSelector& b) {
  v1::GetCorrespondenceRequest r;
  *r.mutable_a() = a;
  *r.mutable_b() = b;
  return r;
}

v1::GetDistanceRequest distance_request(std::uint32_t a, std::uint32_t b) {
  v1::GetDistanceRequest r;
  *r.mutable_a() = by_id(a);
  *r.mutable_b() = by_id(b);
  return r;
}

using Stub = v1::QueryService::Stub;

TEST(QueryService, StatusAndShapesDescribeTheStore) {
  const TempDir tmp;
  const fs::path dir = make_store(tmp, 14, true);
  const Served s(dir);
  v1::StoreStatus status;
  ASSERT_TRUE(s.call(&Stub::GetStoreStatus, v1::GetStoreStatusRequest{}, status).ok());
  EXPECT_EQ(status.run_kind(), "allpairs");
  EXPECT_EQ(status.method(), "baseline");
  EXPECT_EQ(status.seed(), 3u);
  EXPECT_EQ(status.shape_count(), kShapes);
  EXPECT_EQ(status.pairs_total(), 28u);
  EXPECT_EQ(status.pairs_committed(), 14u);
  EXPECT_TRUE(status.still_writing());
  EXPECT_FALSE(status.complete());
  EXPECT_TRUE(status.consolidated());
  EXPECT_EQ(status.collection_fingerprint(), testing::small_manifest(kShapes, "baseline", 3).fingerprint());
  const auto all = fixture_pairs(kShapes);
  EXPECT_EQ(status.pairs_failed(),
            static_cast<std::uint64_t>(std::count_if(all.begin(), all.begin() + 14, [](const auto& r) { return !r.ok; })));

  v1::RunList runs;
  ASSERT_TRUE(s.call(&Stub::ListRuns, v1::ListRunsRequest{}, runs).ok());
  ASSERT_EQ(runs.runs_size(), 1);
  EXPECT_EQ(runs.runs(0).kind(), "allpairs");
  EXPECT_EQ(runs.runs(0).tasks_committed(), 14u);

  v1::ShapeList list;
  ASSERT_TRUE(s.call(&Stub::ListShapes, v1::ListShapesRequest{}, list).ok());
  ASSERT_EQ(list.shapes_size(), static_cast<int>(kShapes));
  EXPECT_EQ(list.shapes(3).name(), "shape3");
  EXPECT_EQ(list.shapes(3).id(), 3u);
  v1::ListShapesRequest page;
  page.set_offset(6);
  page.set_limit(5);
  ASSERT_TRUE(s.call(&Stub::ListShapes, page, list).ok());
  ASSERT_EQ(list.shapes_size(), 2);
  EXPECT_EQ(list.shapes(0).id(), 6u);
  EXPECT_EQ(list.shape_count(), kShapes);

  v1::GetShapeRequest shape_request;
  *shape_request.mutable_shape() = by_name("shape1");
  v1::Shape shape;
  ASSERT_TRUE(s.call(&Stub::GetShape, shape_request, shape).ok());
  const auto manifest = testing::small_manifest(kShapes, "baseline", 3);
  EXPECT_EQ(shape.graph_json(), manifest.shapes[1].graph_json);
  EXPECT_EQ(shape.summary().part_count(), manifest.shapes[1].part_count);
  ASSERT_EQ(shape.parts_size(), static_cast<int>(manifest.shapes[1].part_count));
  EXPECT_EQ(shape.parts(0).name(), testing::simple_chair().parts[PartId{0}].name);
  EXPECT_GT(shape.contact_count(), 0u);
  // No server path anywhere in the answers.
  EXPECT_EQ(status.DebugString().find(dir.string()), std::string::npos);
  EXPECT_EQ(shape.DebugString().find("/in/"), std::string::npos);
}

TEST(QueryService, DistancesRowsAndNearestFollowTheStore) {
  const TempDir tmp;
  const fs::path dir = make_store(tmp, 21, false);
  const Served s(dir);
  const auto all = fixture_pairs(kShapes);
  for (std::uint64_t k = 0; k < all.size(); ++k) {
    const auto& want = all[k];
    v1::Distance d;
    ASSERT_TRUE(s.call(&Stub::GetDistance, distance_request(want.target, want.source), d).ok());
    EXPECT_EQ(d.a(), want.target);
    if (k >= 21) {
      EXPECT_EQ(d.state(), v1::PAIR_STATE_PENDING) << k;
      EXPECT_TRUE(std::isnan(d.distance()));
    } else if (!want.ok) {
      EXPECT_EQ(d.state(), v1::PAIR_STATE_FAILED) << k;
    } else {
      EXPECT_EQ(d.state(), v1::PAIR_STATE_COMPUTED) << k;
      EXPECT_EQ(d.distance(), want.energy);
    }
  }
  v1::Distance self;
  ASSERT_TRUE(s.call(&Stub::GetDistance, distance_request(2, 2), self).ok());
  EXPECT_EQ(self.distance(), 0.0);
  EXPECT_EQ(self.state(), v1::PAIR_STATE_COMPUTED);

  const auto reader = storage::StoreReader::open(dir);
  for (std::uint32_t i = 0; i < kShapes; ++i) {
    v1::GetDistanceRowRequest rr;
    *rr.mutable_shape() = by_id(i);
    v1::DistanceRow row;
    ASSERT_TRUE(s.call(&Stub::GetDistanceRow, rr, row).ok());
    const auto want = reader->distance_row(i);
    ASSERT_EQ(row.distances_size(), static_cast<int>(kShapes));
    for (std::uint32_t j = 0; j < kShapes; ++j) {
      if (std::isnan(want[j]))
        EXPECT_TRUE(std::isnan(row.distances(static_cast<int>(j))));
      else
        EXPECT_EQ(row.distances(static_cast<int>(j)), want[j]);
    }
    v1::NearestRequest nr;
    *nr.mutable_shape() = by_name("shape" + std::to_string(i));
    nr.set_k(3);
    v1::NearestShapes nearest;
    ASSERT_TRUE(s.call(&Stub::Nearest, nr, nearest).ok());
    EXPECT_EQ(nearest.distance(), v1::DISTANCE_KIND_COVERED);  // the default of `store nearest`
    EXPECT_EQ(nearest.uncovered_weight(), 0.5);
    nr.set_distance(v1::DISTANCE_KIND_ENERGY);  // the stored distance, as the row
    nearest.Clear();
    ASSERT_TRUE(s.call(&Stub::Nearest, nr, nearest).ok());
    EXPECT_EQ(nearest.distance(), v1::DISTANCE_KIND_ENERGY);
    const auto expected = nearest_shapes(want, i, 3);
    ASSERT_EQ(nearest.neighbours_size(), static_cast<int>(expected.size()));
    for (std::size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(nearest.neighbours(static_cast<int>(k)).shape().id(), expected[k].shape);
      EXPECT_EQ(nearest.neighbours(static_cast<int>(k)).distance(), expected[k].distance);
    }
  }
}

TEST(QueryService, CorrespondencesAreOrientedAsAsked) {
  const TempDir tmp;
  const fs::path dir = make_store(tmp, 28, true);
  const Served s(dir);
  const storage::PairRecord want = fixture_pair(1, 5);  // ok, forward 0.15, backward 0.51
  ASSERT_TRUE(want.ok);
  const auto chair = testing::simple_chair();

  v1::Correspondence forward;
  ASSERT_TRUE(s.call(&Stub::GetCorrespondence, pair_request(by_name("shape1"), by_id(5)), forward).ok());
  EXPECT_EQ(forward.state(), v1::PAIR_STATE_COMPUTED);
  EXPECT_EQ(forward.source().id(), 1u);
  EXPECT_EQ(forward.target().id(), 5u);
  EXPECT_EQ(forward.energies().total(), want.energy);
  EXPECT_EQ(forward.energies().source_to_target(), want.energy_forward);
  EXPECT_EQ(forward.energies().target_to_source(), want.energy_backward);
  EXPECT_EQ(forward.energies().deformation(), want.deformation);
  EXPECT_EQ(forward.direction(), v1::DIRECTION_SOURCE_TO_TARGET);
  EXPECT_EQ(forward.turned_shape(), 5u);
  ASSERT_EQ(forward.matches_size(), 3);
  for (int k = 0; k < 3; ++k) {
    const auto& m = forward.matches(k);
    EXPECT_EQ(m.index(), static_cast<std::uint32_t>(k));
    ASSERT_EQ(m.source_parts_size(), 1);
    ASSERT_EQ(m.target_parts_size(), 1);
    EXPECT_EQ(m.source_parts(0).id(), static_cast<std::uint32_t>(k));
    EXPECT_EQ(m.target_parts(0).id(), static_cast<std::uint32_t>(k + 1));
    EXPECT_EQ(m.source_parts(0).name(), chair.parts[PartId{static_cast<std::uint32_t>(k)}].name);  // shape1 is a chair
    EXPECT_EQ(m.kind(), v1::MATCH_KIND_ONE_TO_ONE);
    EXPECT_EQ(m.origin(), v1::MATCH_ORIGIN_SEARCH);
    EXPECT_EQ(m.split(), v1::SPLIT_FORM_NONE);
  }
  EXPECT_EQ(forward.unmatched_source_size(), 0);
  ASSERT_EQ(forward.unmatched_target_size(), 1);
  EXPECT_EQ(forward.unmatched_target(0).id(), 4u);

  v1::Correspondence backward;
  ASSERT_TRUE(s.call(&Stub::GetCorrespondence, pair_request(by_id(5), by_name("shape1")), backward).ok());
  EXPECT_EQ(backward.source().id(), 5u);
  EXPECT_EQ(backward.energies().source_to_target(), want.energy_backward);
  EXPECT_EQ(backward.energies().target_to_source(), want.energy_forward);
  EXPECT_EQ(backward.direction(), v1::DIRECTION_TARGET_TO_SOURCE);
  ASSERT_EQ(backward.matches_size(), 3);
  EXPECT_EQ(backward.matches(2).source_parts(0).id(), 3u);
  EXPECT_EQ(backward.matches(2).source_parts(0).name(), chair.parts[PartId{3}].name);  // odd shapes are chairs
  EXPECT_EQ(backward.matches(2).target_parts(0).id(), 2u);
  ASSERT_EQ(backward.unmatched_source_size(), 1);
  EXPECT_EQ(backward.unmatched_source(0).id(), 4u);

  const storage::PairRecord failed = fixture_pair(0, 4);
  ASSERT_FALSE(failed.ok);
  v1::Correspondence f;
  ASSERT_TRUE(s.call(&Stub::GetCorrespondence, pair_request(by_id(4), by_id(0)), f).ok());
  EXPECT_EQ(f.state(), v1::PAIR_STATE_FAILED);
  EXPECT_EQ(f.error(), failed.error);
  EXPECT_EQ(f.matches_size(), 0);
}

TEST(QueryService, CutPiecesAndSplitsKeepTheirSideWhenReversed) {
  const TempDir tmp;
  const fs::path dir = tmp / "store";
  auto store = AllPairsStore::open(dir, testing::small_manifest(3, "geotopo", 1), false);
  storage::PairRecord r = fixture_pair(0, 1);
  // Match 0: source part 2 cut into target parts 3 and 1 (pieces 0 and 1), then a clone merge.
  using storage::schema::MatchKind;
  r.part_pairs = {
      {0, 2, 3, static_cast<std::uint8_t>(MatchKind::Split), 0, 2, 0},
      {0, 2, 1, static_cast<std::uint8_t>(MatchKind::Split), 0, 2, 1},
      {1, 0, 0, static_cast<std::uint8_t>(MatchKind::Merge), 2, 1, storage::schema::kNoPiece},
      {1, 1, 0, static_cast<std::uint8_t>(MatchKind::Merge), 2, 1, storage::schema::kNoPiece},
      {2, 4, storage::schema::kNoPart, static_cast<std::uint8_t>(MatchKind::ToNothing), 1, 0, storage::schema::kNoPiece}};
  store.commit_records({r, fixture_pair(0, 2), fixture_pair(1, 2)});
  const Served s(dir);
  v1::Correspondence c;
  ASSERT_TRUE(s.call(&Stub::GetCorrespondence, pair_request(by_id(0), by_id(1)), c).ok());
  ASSERT_EQ(c.matches_size(), 3);
  EXPECT_EQ(c.matches(0).kind(), v1::MATCH_KIND_SPLIT);
  EXPECT_EQ(c.matches(0).split(), v1::SPLIT_FORM_CUT);
  ASSERT_EQ(c.matches(0).target_parts_size(), 2);
  EXPECT_EQ(c.matches(0).target_parts(0).id(), 1u);  // ascending id
  ASSERT_EQ(c.matches(0).pieces_size(), 2);
  EXPECT_EQ(c.matches(0).pieces(0).part(), 3u);  // piece 0 went to target part 3
  EXPECT_FALSE(c.matches(0).pieces(0).on_source());
  EXPECT_EQ(c.matches(0).pieces(1).part(), 1u);
  EXPECT_EQ(c.matches(1).kind(), v1::MATCH_KIND_MERGE);
  EXPECT_EQ(c.matches(1).origin(), v1::MATCH_ORIGIN_EXPANSION);
  EXPECT_EQ(c.matches(1).split(), v1::SPLIT_FORM_CLONE);
  EXPECT_EQ(c.matches(2).kind(), v1::MATCH_KIND_TO_NOTHING);
  EXPECT_EQ(c.matches(2).origin(), v1::MATCH_ORIGIN_COVERAGE);
  EXPECT_EQ(c.matches(2).source_parts_size(), 1);
  EXPECT_EQ(c.matches(2).target_parts_size(), 0);

  v1::Correspondence back;
  ASSERT_TRUE(s.call(&Stub::GetCorrespondence, pair_request(by_id(1), by_id(0)), back).ok());
  EXPECT_EQ(back.matches(0).kind(), v1::MATCH_KIND_MERGE);
  ASSERT_EQ(back.matches(0).source_parts_size(), 2);
  ASSERT_EQ(back.matches(0).pieces_size(), 2);
  EXPECT_TRUE(back.matches(0).pieces(0).on_source());
  EXPECT_EQ(back.matches(0).pieces(0).part(), 3u);
  EXPECT_EQ(back.matches(1).kind(), v1::MATCH_KIND_SPLIT);
  EXPECT_EQ(back.matches(2).source_parts_size(), 0);
  EXPECT_EQ(back.matches(2).target_parts_size(), 1);
}

TEST(QueryService, BadArgumentsAndUnknownIdsGetTheirCodesNamingTheField) {
  const TempDir tmp;
  const Served s(make_store(tmp, 28, true));
  v1::Distance d;
  grpc::Status st = s.call(&Stub::GetDistance, distance_request(0, kShapes), d);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(st.error_message().find("b: no shape with id 8"), std::string::npos) << st.error_message();
  v1::GetDistanceRequest missing;
  *missing.mutable_b() = by_id(1);
  st = s.call(&Stub::GetDistance, missing, d);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("a: required"), std::string::npos) << st.error_message();
  v1::GetShapeRequest empty_selector;
  empty_selector.mutable_shape();
  v1::Shape shape;
  st = s.call(&Stub::GetShape, empty_selector, shape);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("shape: required"), std::string::npos);
  v1::GetShapeRequest unknown;
  *unknown.mutable_shape() = by_name("no-such-shape");
  st = s.call(&Stub::GetShape, unknown, shape);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(st.error_message().find("'no-such-shape'"), std::string::npos);
  v1::NearestRequest zero;
  *zero.mutable_shape() = by_id(0);
  v1::NearestShapes nearest;
  st = s.call(&Stub::Nearest, zero, nearest);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("k:"), std::string::npos);
  zero.set_k(2);
  zero.set_uncovered_weight(-1.0);
  st = s.call(&Stub::Nearest, zero, nearest);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(st.error_message().rfind("uncovered_weight: ", 0), 0u) << st.error_message();
  zero.clear_uncovered_weight();
  zero.set_distance(static_cast<v1::DistanceKind>(9));
  st = s.call(&Stub::Nearest, zero, nearest);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(st.error_message().rfind("distance: ", 0), 0u) << st.error_message();
  v1::Correspondence c;
  st = s.call(&Stub::GetCorrespondence, pair_request(by_id(2), by_name("shape2")), c);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("b:"), std::string::npos);
  v1::LiveInBetweenRequest live;
  *live.mutable_a() = by_id(0);
  *live.mutable_b() = by_id(1);
  live.set_t(1.5);
  v1::InBetween inbetween;
  st = s.call(&Stub::LiveInBetween, live, inbetween);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("t:"), std::string::npos);

  // A deadline already past: the call is not run.
  grpc::ClientContext late;
  late.set_deadline(std::chrono::system_clock::now() - std::chrono::seconds(1));
  st = s.stub->GetDistance(&late, distance_request(0, 1), &d);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
}

TEST(QueryService, AnalysisAndBlendRpcsNameTheCommandThatProducesTheirData) {
  const TempDir tmp;
  const Served s(make_store(tmp, 28, true));
  const auto expect_precondition = [](const grpc::Status& st, const char* command) {
    EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << st.error_message();
    EXPECT_NE(st.error_message().find(command), std::string::npos) << st.error_message();
  };
  v1::Medoids medoids;
  expect_precondition(s.call(&Stub::GetMedoids, v1::GetMedoidsRequest{}, medoids), "topomorph analyze");
  v1::Clusters clusters;
  expect_precondition(s.call(&Stub::GetClusters, v1::GetClustersRequest{}, clusters), "topomorph analyze");
  v1::PartClasses classes;
  expect_precondition(s.call(&Stub::GetPartClasses, v1::GetPartClassesRequest{}, classes), "topomorph analyze");
  v1::Embedding embedding;
  expect_precondition(s.call(&Stub::GetEmbedding, v1::GetEmbeddingRequest{}, embedding), "topomorph analyze");
  v1::GetTransitiveCorrespondenceRequest tr;
  *tr.mutable_a() = by_id(0);
  *tr.mutable_b() = by_id(1);
  v1::TransitiveCorrespondence transitive;
  expect_precondition(s.call(&Stub::GetTransitiveCorrespondence, tr, transitive), "topomorph analyze");
  v1::ListBlendPathsRequest lr;
  *lr.mutable_a() = by_id(0);
  *lr.mutable_b() = by_id(1);
  v1::BlendPaths paths;
  expect_precondition(s.call(&Stub::ListBlendPaths, lr, paths), "topomorph blend");
  v1::GetInBetweenRequest ir;
  *ir.mutable_a() = by_id(0);
  *ir.mutable_b() = by_id(1);
  v1::InBetween inbetween;
  expect_precondition(s.call(&Stub::GetInBetween, ir, inbetween), "topomorph blend");
  v1::GetMeshRequest mesh;
  *mesh.mutable_stored() = ir;
  mesh.set_format(v1::MESH_FORMAT_OBJ);
  grpc::ClientContext context;
  engine::prepare_call(context, s.client);
  auto reader = s.stub->GetMesh(&context, mesh);
  v1::MeshChunk chunk;
  EXPECT_FALSE(reader->Read(&chunk));
  expect_precondition(reader->Finish(), "topomorph blend");
  // The unknown-id check comes first.
  *tr.mutable_b() = by_name("nope");
  EXPECT_EQ(s.call(&Stub::GetTransitiveCorrespondence, tr, transitive).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST(QueryService, AnalysisRpcsServeWhatTopomorphAnalyzeStored) {
  const TempDir tmp;
  const std::string bin = TOPOMORPH_BINARY;
  const fs::path collection = tmp / "collection", dir = tmp / "store";
  ASSERT_EQ(
      testing::run_command(bin + " --log-level warn generate --category all --count 2 --seed 9 --out " + collection.string())
          .exit_code,
      0);
  ASSERT_EQ(testing::run_command(bin + " --log-level warn allpairs --collection " + collection.string() + " --out " +
                                 dir.string() + " --method baseline --threads 1")
                .exit_code,
            0);
  // Served before the analysis exists: the command is named; after it is written: served
  // without a restart.
  QueryServer::Options options;
  options.refresh_interval = std::chrono::milliseconds(10);
  const Served s(dir, options);
  v1::Medoids medoids;
  grpc::Status st = s.call(&Stub::GetMedoids, v1::GetMedoidsRequest{}, medoids);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  const auto analyzed = testing::run_command(bin + " --log-level warn analyze " + dir.string());
  ASSERT_EQ(analyzed.exit_code, 0) << analyzed.err;
  for (int wait = 0; wait < 300; ++wait) {
    st = s.call(&Stub::GetMedoids, v1::GetMedoidsRequest{}, medoids);
    if (st.ok()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(st.ok()) << st.error_message();
  const auto analysis = storage::AnalysisReader::open(dir);
  ASSERT_EQ(medoids.medoids_size(), static_cast<int>(analysis->medoids().size()));
  for (int k = 0; k < medoids.medoids_size(); ++k) {
    EXPECT_EQ(medoids.medoids(k).shape().id(), analysis->medoids()[static_cast<std::size_t>(k)].shape);
    EXPECT_EQ(medoids.medoids(k).distance_sum(), analysis->medoids()[static_cast<std::size_t>(k)].distance_sum);
  }
  EXPECT_EQ(medoids.k_medoids_size(), static_cast<int>(analysis->k_medoids().medoids.size()));
  EXPECT_EQ(std::vector<std::uint32_t>(medoids.assignment().begin(), medoids.assignment().end()),
            analysis->k_medoids().assignment);

  v1::Clusters clusters;
  ASSERT_TRUE(s.call(&Stub::GetClusters, v1::GetClustersRequest{}, clusters).ok());
  EXPECT_EQ(std::vector<std::uint32_t>(clusters.cluster().begin(), clusters.cluster().end()), analysis->clusters().cluster);
  EXPECT_EQ(clusters.count(), analysis->clusters().count);
  EXPECT_EQ(clusters.dendrogram_size(), static_cast<int>(analysis->clusters().dendrogram.size()));

  v1::GetPartClassesRequest pr;
  *pr.add_shapes() = by_id(1);
  v1::PartClasses classes;
  ASSERT_TRUE(s.call(&Stub::GetPartClasses, pr, classes).ok());
  ASSERT_EQ(classes.shapes_size(), 1);
  const auto& parts = analysis->parts();
  EXPECT_EQ(std::vector<std::uint32_t>(classes.shapes(0).part_class().begin(), classes.shapes(0).part_class().end()),
            std::vector<std::uint32_t>(parts.part_class.begin() + static_cast<std::ptrdiff_t>(parts.shape_offsets[1]),
                                       parts.part_class.begin() + static_cast<std::ptrdiff_t>(parts.shape_offsets[2])));
  EXPECT_GT(classes.class_count(), 0u);

  v1::Embedding embedding;
  ASSERT_TRUE(s.call(&Stub::GetEmbedding, v1::GetEmbeddingRequest{}, embedding).ok());
  ASSERT_EQ(embedding.points_size(), static_cast<int>(analysis->shape_count()));
  EXPECT_EQ(embedding.points(3).x(), analysis->embedding().points[6]);
  EXPECT_EQ(embedding.edges_size(), static_cast<int>(analysis->embedding().edges.size()));
  EXPECT_EQ(embedding.stress(), analysis->embedding().stress);

  // Every pair's transitive answer agrees with the analysis (bridged or kept direct).
  const std::uint32_t n = analysis->shape_count();
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = 0; j < n; ++j) {
      if (i == j) continue;
      v1::GetTransitiveCorrespondenceRequest tr;
      *tr.mutable_a() = by_id(i);
      *tr.mutable_b() = by_id(j);
      v1::TransitiveCorrespondence t;
      ASSERT_TRUE(s.call(&Stub::GetTransitiveCorrespondence, tr, t).ok());
      const auto want = analysis->transitive(i, j);
      ASSERT_EQ(t.has_bridge(), want.has_value()) << i << "," << j;
      if (!want) continue;
      ASSERT_EQ(t.path_size(), static_cast<int>(want->path.size()));
      EXPECT_EQ(t.path(0).id(), i);
      EXPECT_EQ(t.cost(), want->row.cost);
      ASSERT_EQ(t.part_pairs_size(), static_cast<int>(want->part_pairs.size()));
    }
  v1::RunList runs;
  ASSERT_TRUE(s.call(&Stub::ListRuns, v1::ListRunsRequest{}, runs).ok());
  ASSERT_EQ(runs.runs_size(), 2);
  EXPECT_EQ(runs.runs(1).kind(), "analysis");
  EXPECT_GE(runs.runs(1).served_by_size(), 1);
}

TEST(QueryService, ATokenIsRequiredWhenConfigured) {
  const TempDir tmp;
  const fs::path dir = make_store(tmp, 28, true);
  QueryServer::Options options;
  options.token = "s3cret-token";
  const Served open_client(dir, options);
  v1::StoreStatus status;
  grpc::Status st = open_client.call(&Stub::GetStoreStatus, v1::GetStoreStatusRequest{}, status);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  {
    grpc::ClientContext context;
    context.AddMetadata("authorization", "Bearer s3cret-tokeN");
    EXPECT_EQ(open_client.stub->GetStoreStatus(&context, v1::GetStoreStatusRequest{}, &status).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
  }
  {
    grpc::ClientContext context;
    context.AddMetadata("authorization", "s3cret-token");
    EXPECT_EQ(open_client.stub->GetStoreStatus(&context, v1::GetStoreStatusRequest{}, &status).error_code(),
              grpc::StatusCode::UNAUTHENTICATED);
  }
  ClientOptions with_token;
  with_token.token = "s3cret-token";
  auto stub = v1::QueryService::NewStub(engine::connect_channel(open_client.address, with_token));
  grpc::ClientContext context;
  engine::prepare_call(context, with_token);
  EXPECT_TRUE(stub->GetStoreStatus(&context, v1::GetStoreStatusRequest{}, &status).ok());
  EXPECT_EQ(status.pairs_committed(), 28u);
}

TEST(QueryService, ConstantTimeCompareAgreesWithEquality) {
  EXPECT_TRUE(engine::equal_in_constant_time("Bearer abc", "Bearer abc"));
  EXPECT_FALSE(engine::equal_in_constant_time("Bearer abd", "Bearer abc"));
  EXPECT_FALSE(engine::equal_in_constant_time("Bearer ab", "Bearer abc"));
  EXPECT_FALSE(engine::equal_in_constant_time("Bearer abcd", "Bearer abc"));
  EXPECT_FALSE(engine::equal_in_constant_time("", "x"));
  EXPECT_TRUE(engine::equal_in_constant_time("", ""));
}

TEST(QueryServer, RefusesNonLoopbackWithoutATokenAndHalfATlsPair) {
  EXPECT_TRUE(engine::is_loopback_address("127.0.0.1:50051"));
  EXPECT_TRUE(engine::is_loopback_address("127.4.0.9:1"));
  EXPECT_TRUE(engine::is_loopback_address("localhost:50051"));
  EXPECT_TRUE(engine::is_loopback_address("[::1]:50051"));
  EXPECT_TRUE(engine::is_loopback_address("unix:/tmp/topomorph.sock"));
  EXPECT_FALSE(engine::is_loopback_address("0.0.0.0:50051"));
  EXPECT_FALSE(engine::is_loopback_address("[::]:50051"));
  EXPECT_FALSE(engine::is_loopback_address("10.0.0.5:50051"));
  EXPECT_FALSE(engine::is_loopback_address("127.0.0.1.example.com:50051"));
  const TempDir tmp;
  const fs::path dir = make_store(tmp, 7, false);
  QueryServer::Options wide;
  wide.listen = "0.0.0.0:0";
  EXPECT_THROW((void)QueryServer::start(dir, wide), InvalidInput);
  QueryServer::Options half;
  half.listen = "127.0.0.1:0";
  half.tls_cert_pem = "x";
  EXPECT_THROW((void)QueryServer::start(dir, half), InvalidInput);
  EXPECT_THROW((void)QueryServer::start(tmp / "no-store", half), InvalidInput);
  half.tls_cert_pem.clear();
  EXPECT_THROW((void)QueryServer::start(tmp / "no-store", half), MissingInput);
}

TEST(QueryServer, ServesTlsWithACertificateMadeByOpenssl) {
  const TempDir tmp;
  const fs::path dir = make_store(tmp, 28, true);
  const fs::path key = tmp / "server.key", cert = tmp / "server.crt";
  const auto made = testing::run_command(
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost -addext "
      "subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
      key.string() + " -out " + cert.string());
  if (made.exit_code == 127) GTEST_SKIP() << "openssl is not installed";
  ASSERT_EQ(made.exit_code, 0) << made.err;
  QueryServer::Options options;
  options.tls_cert_pem = storage::read_file(cert);
  options.tls_key_pem = storage::read_file(key);
  ClientOptions client;
  client.tls_ca_pem = options.tls_cert_pem;
  const Served s(dir, options, client);
  v1::Distance d;
  ASSERT_TRUE(s.call(&Stub::GetDistance, distance_request(1, 2), d).ok());
  EXPECT_EQ(d.distance(), fixture_pair(1, 2).energy);
  // A plaintext client cannot talk to it.
  ClientOptions plain;
  plain.timeout = std::chrono::milliseconds(2000);
  auto stub = v1::QueryService::NewStub(engine::connect_channel(s.address, plain));
  grpc::ClientContext context;
  engine::prepare_call(context, plain);
  EXPECT_FALSE(stub->GetDistance(&context, distance_request(1, 2), &d).ok());
}

TEST(QueryServer, ThirtyTwoClientsSeeOnlyCommittedStatesWhileAWriterCommits) {
  const TempDir tmp;
  const fs::path dir = tmp / "live";
  const std::uint32_t n = 24;  // 276 pairs in batches of 12
  const auto all = fixture_pairs(n);
  auto store = AllPairsStore::open(dir, testing::small_manifest(n, "baseline", 3), false);
  store.commit_records({all.begin(), all.begin() + 12});
  QueryServer::Options options;
  options.listen = "127.0.0.1:0";
  options.refresh_interval = std::chrono::milliseconds(5);
  const auto server = QueryServer::start(dir, options);
  const std::string address = "127.0.0.1:" + std::to_string(server->port());

  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::size_t k = 12; k < all.size(); k += 12) {
      store.commit_records({all.begin() + static_cast<std::ptrdiff_t>(k),
                            all.begin() + static_cast<std::ptrdiff_t>(std::min(k + 12, all.size()))});
      if (k == 144) store.consolidate({});  // a consolidation midway, as a resumed run does
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    done = true;
  });
  std::atomic<int> bad{0}, calls{0}, pending{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 32; ++c)
    clients.emplace_back([&, c] {
      ClientOptions co;
      co.own_connection = c % 4 == 0;
      auto stub = v1::QueryService::NewStub(engine::connect_channel(address, co));
      std::uint64_t seen = 0;
      bool last_round = false;
      for (std::uint64_t k = static_cast<std::uint64_t>(c);; k = (k + 37) % all.size()) {
        if (last_round && done) break;
        last_round = done;
        grpc::ClientContext sc;
        engine::prepare_call(sc, co);
        v1::StoreStatus status;
        if (!stub->GetStoreStatus(&sc, v1::GetStoreStatusRequest{}, &status).ok()) {
          ++bad;
          continue;
        }
        // A whole number of batches, never fewer than before.
        if (status.pairs_committed() % 12 != 0 || status.pairs_committed() < seen) ++bad;
        seen = status.pairs_committed();
        const auto& want = all[k];
        grpc::ClientContext dc;
        engine::prepare_call(dc, co);
        v1::Distance d;
        if (!stub->GetDistance(&dc, distance_request(want.source, want.target), &d).ok()) ++bad;
        grpc::ClientContext cc;
        engine::prepare_call(cc, co);
        v1::Correspondence corr;
        if (!stub->GetCorrespondence(&cc, pair_request(by_id(want.target), by_id(want.source)), &corr).ok()) ++bad;
        calls += 3;
        if (d.state() == v1::PAIR_STATE_PENDING) {
          ++pending;
          continue;
        }
        if (want.ok ? !(d.state() == v1::PAIR_STATE_COMPUTED && d.distance() == want.energy) : d.state() != v1::PAIR_STATE_FAILED)
          ++bad;
        // Once a distance is seen, the record is committed: a later correspondence call shows it.
        if (corr.state() == v1::PAIR_STATE_COMPUTED &&
            !(want.ok && corr.energies().source_to_target() == want.energy_backward && corr.matches_size() == 3))
          ++bad;
        if (corr.state() == v1::PAIR_STATE_FAILED && (want.ok || corr.error() != want.error)) ++bad;
        if (corr.state() == v1::PAIR_STATE_PENDING) ++bad;
      }
    });
  writer.join();
  for (auto& t : clients) t.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GT(calls.load(), 32 * 3);
  // Everything committed becomes visible without a restart.
  ClientOptions co;
  auto stub = v1::QueryService::NewStub(engine::connect_channel(address, co));
  v1::StoreStatus status;
  for (int wait = 0; wait < 400 && status.pairs_committed() < all.size(); ++wait) {
    grpc::ClientContext context;
    engine::prepare_call(context, co);
    ASSERT_TRUE(stub->GetStoreStatus(&context, v1::GetStoreStatusRequest{}, &status).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(status.pairs_committed(), all.size());
  EXPECT_TRUE(status.complete());
  EXPECT_FALSE(status.still_writing());
}

TEST(QueryServer, ShutdownLetsInFlightCallsFinishAndStopsServing) {
  const TempDir tmp;
  const fs::path dir = make_store(tmp, 28, true);
  Served s(dir);
  v1::Distance d;
  ASSERT_TRUE(s.call(&Stub::GetDistance, distance_request(0, 1), d).ok());
  s.server->shutdown(std::chrono::milliseconds(500));
  s.server->shutdown(std::chrono::milliseconds(500));  // idempotent
  ClientOptions quick;
  quick.timeout = std::chrono::milliseconds(300);
  auto stub = v1::QueryService::NewStub(engine::connect_channel(s.address, quick));
  grpc::ClientContext context;
  engine::prepare_call(context, quick);
  EXPECT_FALSE(stub->GetDistance(&context, distance_request(0, 1), &d).ok());
}

}  // namespace
}  // namespace topomorph
