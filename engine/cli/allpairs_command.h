// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the all-pairs run shared by `allpairs` and `bench allpairs`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/geotopo/geotopo_options.h"
#include "core/graph/structure_graph.h"
#include "scheduler/mpi_dispatcher.h"
#include "scheduler/mpi_session.h"
#include "storage/result_store.h"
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
  std::uint64_t seed = 0;
  std::string method = "geotopo";
  std::uint64_t limit_pairs = 0;
  bool skip_bad = false;
  std::size_t batch_pairs = 256;
  double batch_seconds = 10.0;
  GeoTopoOptions geotopo{};  ///< used with method geotopo; recorded in the store either way
};

/// The shapes of a collection, ordered by name (= shape id).
struct LoadedCollection {
  std::vector<StructureGraph> graphs;
  std::vector<std::string> paths;
  std::vector<storage::SkippedShape> skipped;
};

/// Shape files under `collection` (recursively; hidden entries, meshes, labels and collection.json
/// are not shapes), one per name, ordered by name. \throw InvalidInput naming both files of a
/// duplicate name; MissingInput when the folder is absent or holds no shapes
[[nodiscard]] std::vector<std::filesystem::path> find_shape_files(const std::filesystem::path& collection);

/// Reads every shape. Unreadable files are an error listing each by name, or with `skip_bad`
/// are left out and returned in `skipped`. \throw FormatError / MissingInput / InvalidInput
[[nodiscard]] LoadedCollection load_collection(const std::filesystem::path& collection, bool skip_bad, bool log);

/// One run on every rank of `session` (collective); the summary is meaningful on rank 0.
[[nodiscard]] scheduler::RunSummary run_allpairs(const AllPairsOptions& options, const scheduler::MpiSession& session,
                                                 bool quiet);

}  // namespace topomorph::engine
