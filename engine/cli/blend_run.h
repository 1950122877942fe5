// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what `blend` (one pair) and `blends` (many pairs of a result store) share — their run
// options, the run manifest of a blend run, its pairs' entries, the scheduled run of its paths, and
// each pair's ranking and distinct selection.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/blend/blend_plan.h"
#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"
#include "engine/cli/command.h"
#include "scheduler/mpi_session.h"
#include "scheduler/shard_plan.h"
#include "scheduler/task_dispatcher.h"
#include "storage/blend_record.h"
#include "storage/blend_store.h"
#include "workers/blend_task.h"

namespace topomorph::engine {

/// The command-line options of a blend run, `blend` and `blends` alike: its sizes, its seed and
/// how it is scheduled and committed.
struct BlendRunOptions {
  std::size_t paths = 20, inbetweens = 20, distinct = 4;
  std::uint64_t seed = kDefaultSeed;
  std::size_t threads = 0;
  bool resume = false;
  std::size_t batch_paths = 64;
  double batch_seconds = 10.0;
};

/// Declares BlendRunOptions' flags on `cmd` (worded per pair when the run holds many pairs).
void add_blend_run_options(CLI::App& cmd, BlendRunOptions& o, bool many_pairs);

/// The seed and sizes of the run as the blend tasks take them.
[[nodiscard]] workers::BlendParameters blend_parameters(const BlendRunOptions& o);

/// Runs the planned (pair, path) tasks of a blend run through the scheduler: every path's record (a
/// failed one with its message) is committed to `store` in batches on rank 0 (`store` is null on
/// the other ranks). `pair_at(q)` is pair q's prepared plan.
[[nodiscard]] scheduler::RunSummary run_blend_tasks(
    const scheduler::MpiSession& session, const scheduler::ShardPlan& plan, storage::BlendStore* store,
    const std::function<const workers::PreparedBlendPair&(std::uint64_t pair)>& pair_at,
    const workers::BlendParameters& parameters, const BlendRunOptions& o, const GlobalOptions& global);

/// A blend run's manifest without pairs: seed, sizes, tool version and every plan and filter
/// parameter as canonical `key=value` lines.
[[nodiscard]] storage::BlendManifest make_blend_run_manifest(const BlendPlanOptions& plan, std::uint64_t seed, std::size_t paths,
                                                             std::size_t inbetweens, std::size_t distinct);

/// The entry of pair source → target (its shapes added to `m`): the correspondence and, when `plan`
/// is set, its nodes and ops; else `error` says why the pair cannot be blended.
[[nodiscard]] storage::BlendPairManifest make_blend_pair_manifest(storage::BlendManifest& m, const StructureGraph& source,
                                                                  const std::string& source_path, const StructureGraph& target,
                                                                  const std::string& target_path, const Correspondence& c,
                                                                  const std::string& origin, const BlendPlan* plan,
                                                                  std::string error);

/// Ranking (failed paths last) and the k distinct in-betweens of one pair from its committed
/// records (the kept in-betweens carry their descriptors, so nothing is re-described).
[[nodiscard]] storage::BlendSelection select_from_records(const std::vector<storage::BlendRecord>& records, std::size_t k);

}  // namespace topomorph::engine
