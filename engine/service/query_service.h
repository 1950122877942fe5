// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the topomorph.v1 QueryService over one result store — one thin method per RPC that
// reads the store and converts; errors become a grpc::Status in exactly one place.
//
// Concurrency (no global lock around HDF5 on the hot path):
//  - GetDistance, GetDistanceRow, Nearest, GetStoreStatus read the StoreReader's in-memory distance
//    matrix and counts under its reader (shared) lock only: no HDF5 call, no exclusive lock.
//  - ListShapes, GetShape and every name lookup read tables built once at construction (the
//    manifest is immutable for the life of a store): no lock at all.
//  - GetCorrespondence reads committed pair records through a sharded cache (64 shards, each with
//    its own mutex, a byte budget in all). A committed record never changes, so a hit is final; only
//    a miss reaches the store, where a record of a batch file is decoded from memory and a record
//    of results.h5 is read under StoreReader's HDF5 serialisation (serial HDF5 is not thread-safe).
//  - The analyses (`topomorph analyze`) are read once into memory by storage::AnalysisReader and
//    served from it; a re-published analysis is swapped in as a whole (a pointer copy under a mutex).
//  - Blend runs (RESULTS/blends/<RUN>/, engine/service/blend_runs.h): a published run through one
//    storage::BlendReader per (run, pair), opened on first use, each with its own mutex; a run still
//    writing (or stopped before consolidating) through storage::BlendRunProgress, whose immutable
//    per-pair snapshots of the committed batches are swapped in on every rescan and read unlocked.
//  - LiveInBetween prepares a pair once (bounded cache, engine/service/live_blends.h) and evaluates
//    the in-between per call without a lock; GetMesh likewise caches plans with part surfaces.
//    With Options::live_slots = N, at most N LiveInBetween calls compute at once, admitted oldest
//    first; a call whose deadline passes while it waits gets DEADLINE_EXCEEDED. Default: no limit.
//  - Live writes: QueryServer refreshes the reader on a timer; StoreReader::refresh reads new
//    batches without a lock and swaps them in under a short exclusive lock, so every answer
//    reflects a whole number of committed batches.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "topomorph/v1/query_service.grpc.pb.h"

namespace topomorph::storage {
class StoreReader;
class AnalysisReader;
}  // namespace topomorph::storage

namespace topomorph::engine {

/// The hot RPCs (GetDistance, GetDistanceRow, Nearest, GetCorrespondence, GetStoreStatus) use the
/// callback API: they run on gRPC's own polling threads without a hand-off to the sync thread pool
/// (they never block: memory reads, at most one cached record decode). The others, which may
/// compute for milliseconds to seconds (LiveInBetween, GetMesh) or read files, stay synchronous.
using QueryServiceBase = v1::QueryService::WithCallbackMethod_GetStoreStatus<v1::QueryService::WithCallbackMethod_GetDistance<
    v1::QueryService::WithCallbackMethod_GetDistanceRow<v1::QueryService::WithCallbackMethod_Nearest<
        v1::QueryService::WithCallbackMethod_GetCorrespondence<v1::QueryService::Service>>>>>;

class QueryService final : public QueryServiceBase {
 public:
  struct Options {
    /// Bearer token every QueryService call must carry (`authorization: Bearer <token>`); empty =
    /// no authentication. Compared in constant time.
    std::string token;
    /// Bytes of decoded correspondence records kept in memory.
    std::size_t correspondence_cache_bytes = std::size_t{256} << 20;
    /// The version the server reports (StoreStatus.server_version).
    std::string server_version;
    /// The served RESULTS folder: its blends/ runs answer the blend RPCs, and the shape files its
    /// manifest names give the meshes of GetMesh. Empty = the store's own folder.
    std::filesystem::path results;
    /// Pairs kept prepared for LiveInBetween (plans, about 1 MB each for 20-part shapes).
    std::size_t live_plan_capacity = 64;
    /// Pairs kept prepared for GetMesh (plans with their part surfaces, a few MB per blended part).
    std::size_t mesh_plan_capacity = 4;
    /// Bytes of mesh file per MeshChunk (kept under the message limit).
    std::size_t mesh_chunk_bytes = std::size_t{1} << 20;
    /// LiveInBetween calls computing at once (the rest wait, oldest first: engine/service/fifo_gate.h);
    /// 0 = no limit (gRPC's sync server runs each call on its own thread).
    std::size_t live_slots = 0;
  };

  /// \pre reader != nullptr; it outlives no one: the service shares it with the refresher
  QueryService(std::shared_ptr<const storage::StoreReader> reader, Options options);
  ~QueryService() override;
  QueryService(const QueryService&) = delete;
  QueryService& operator=(const QueryService&) = delete;

  /// Serves `analysis` (RESULTS/analysis/, `topomorph analyze`) from now on; nullptr = none, and the
  /// analysis RPCs answer FAILED_PRECONDITION with `problem`. Callable while serving: a call holds
  /// the analysis it started with.
  void set_analysis(std::shared_ptr<const storage::AnalysisReader> analysis, std::string problem);

  /// Looks at RESULTS/blends/ again (runs started, committed to, published or republished since).
  /// Callable while serving.
  void rescan_blends();

  grpc::ServerUnaryReactor* GetStoreStatus(grpc::CallbackServerContext* context, const v1::GetStoreStatusRequest* request,
                                           v1::StoreStatus* response) override;
  grpc::Status ListRuns(grpc::ServerContext* context, const v1::ListRunsRequest* request, v1::RunList* response) override;
  grpc::Status ListShapes(grpc::ServerContext* context, const v1::ListShapesRequest* request, v1::ShapeList* response) override;
  grpc::Status GetShape(grpc::ServerContext* context, const v1::GetShapeRequest* request, v1::Shape* response) override;
  grpc::ServerUnaryReactor* GetDistance(grpc::CallbackServerContext* context, const v1::GetDistanceRequest* request,
                                        v1::Distance* response) override;
  grpc::ServerUnaryReactor* GetDistanceRow(grpc::CallbackServerContext* context, const v1::GetDistanceRowRequest* request,
                                           v1::DistanceRow* response) override;
  grpc::ServerUnaryReactor* Nearest(grpc::CallbackServerContext* context, const v1::NearestRequest* request,
                                    v1::NearestShapes* response) override;
  grpc::ServerUnaryReactor* GetCorrespondence(grpc::CallbackServerContext* context, const v1::GetCorrespondenceRequest* request,
                                              v1::Correspondence* response) override;
  grpc::Status GetMedoids(grpc::ServerContext* context, const v1::GetMedoidsRequest* request, v1::Medoids* response) override;
  grpc::Status GetClusters(grpc::ServerContext* context, const v1::GetClustersRequest* request, v1::Clusters* response) override;
  grpc::Status GetPartClasses(grpc::ServerContext* context, const v1::GetPartClassesRequest* request,
                              v1::PartClasses* response) override;
  grpc::Status GetEmbedding(grpc::ServerContext* context, const v1::GetEmbeddingRequest* request,
                            v1::Embedding* response) override;
  grpc::Status GetTransitiveCorrespondence(grpc::ServerContext* context, const v1::GetTransitiveCorrespondenceRequest* request,
                                           v1::TransitiveCorrespondence* response) override;
  grpc::Status ListBlendPaths(grpc::ServerContext* context, const v1::ListBlendPathsRequest* request,
                              v1::BlendPaths* response) override;
  grpc::Status GetInBetween(grpc::ServerContext* context, const v1::GetInBetweenRequest* request,
                            v1::InBetween* response) override;
  grpc::Status LiveInBetween(grpc::ServerContext* context, const v1::LiveInBetweenRequest* request,
                             v1::InBetween* response) override;
  grpc::Status GetMesh(grpc::ServerContext* context, const v1::GetMeshRequest* request,
                       grpc::ServerWriter<v1::MeshChunk>* writer) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True when `presented` equals `expected`, in time independent of where they differ (lengths
/// aside: a length mismatch is rejected after a full pass over `presented`).
[[nodiscard]] bool equal_in_constant_time(std::string_view presented, std::string_view expected);

}  // namespace topomorph::engine
