// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the all-pairs run shared by `allpairs` and `bench allpairs`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/geotopo/geotopo_options.h"
#include "core/graph/structure_graph.h"
#include "engine/cli/command.h"
#include "scheduler/mpi_session.h"
#include "scheduler/task_dispatcher.h"
#include "storage/batch_log.h"
#include "storage/pair_record.h"
#include "storage/shape_collection.h"
#include "workers/correspondence_task.h"

namespace topomorph::engine {

/// Exit code of a finished run in which some pairs failed (each is recorded in the store).
inline constexpr int kExitSomePairsFailed = 2;

struct AllPairsOptions {
  std::filesystem::path collection;
  std::filesystem::path out;
  std::size_t threads = 0;
  std::size_t shard_size = 8;
  bool resume = false;
  std::uint64_t seed = kDefaultSeed;
  std::string method = "geotopo";
  std::uint64_t limit_pairs = 0;
  bool skip_bad = false;
  bool allow_outside_meshes = false;  ///< storage::ReadShapeOptions::allow_outside_meshes
  std::size_t batch_pairs = 256;
  double batch_seconds = 10.0;
  /// Memory bound of the shapes each rank keeps prepared (0 = unbounded).
  std::size_t shape_cache_mb = 4096;
  /// Prepare every shape once per rank and share it across its pairs (the default); false
  /// prepares both shapes again for every pair (how topomorph ran before; `bench allpairs` compares).
  bool reuse_prepared_shapes = true;
  GeoTopoOptions geotopo{};  ///< used with method geotopo; recorded in the store either way
};

/// What an all-pairs run did: the dispatcher's summary and rank 0's store work.
struct AllPairsSummary {
  scheduler::RunSummary run;
  double consolidate_seconds = 0;        ///< writing results.h5 (included in run.store_seconds)
  std::uint64_t shape_preparations = 0;  ///< on rank 0 (= shapes touched when the cache holds them all)
  std::size_t prepared_peak_mb = 0;      ///< rank 0's peak bytes of prepared shapes, MiB
  std::vector<storage::LostBatch> lost;  ///< damaged batches a resume set aside and recomputed
};

/// A worker's record of pair (source < target) in the store's terms: matches expanded into part
/// pair rows (k × m rows per match, with its kind, origin, split form and piece; an empty side
/// gives rows with kNoPart), unmatched parts as side-tagged rows.
[[nodiscard]] storage::PairRecord to_pair_record(const workers::CorrespondenceRecord& record);

/// One run on every rank of `session` (collective); the summary is meaningful on rank 0.
[[nodiscard]] AllPairsSummary run_allpairs(const AllPairsOptions& options, const scheduler::MpiSession& session, bool quiet);

}  // namespace topomorph::engine
