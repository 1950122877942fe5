// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: all-pairs execution across MPI ranks with oneTBB inside each rank (*how* a ShardPlan
// runs). Dynamic master/worker (DynamicDispatch): rank 0 hands out shards on demand to whichever
// rank asks (MPI_ANY_SOURCE), computes shards itself on its own oneTBB arena when it has nothing
// else to do, and is the single writer of the result store. Without MPI the same code runs with
// rank 0 alone.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scheduler/mpi_session.h"
#include "scheduler/progress.h"
#include "scheduler/shard_plan.h"
#include "storage/result_store.h"

namespace topomorph::scheduler {

/// Computes one pair (called concurrently on oneTBB threads; must only read shared inputs and
/// never throw: a failure is returned as ok == false).
using PairRunner = std::function<storage::PairResult(std::uint64_t pair, std::uint32_t source, std::uint32_t target)>;

/// Shards go to ranks in plan order as ranks ask for work.
struct DynamicDispatch {};

struct DispatchOptions {
  std::size_t threads = 0;         ///< oneTBB threads per rank; 0 = every core of the affinity mask
  std::size_t commit_pairs = 256;  ///< pairs per batch file (at most; a batch also closes on time)
  double commit_seconds = 10.0;    ///< a non-empty batch is committed at least this often
  bool consolidate = true;         ///< write results.h5 at the end (not after an interrupt)
  ProgressReporter::Options progress;
};

/// What a run did, for the final summary and `bench allpairs`.
struct RunSummary {
  std::uint64_t pairs_total = 0;   ///< n(n-1)/2
  std::uint64_t pairs_before = 0;  ///< already committed when the run started
  std::uint64_t pairs_planned = 0;
  std::uint64_t pairs_done = 0;  ///< computed and committed by this run
  std::uint64_t pairs_failed = 0;
  std::vector<std::string> failures;  ///< first messages of failed pairs
  double wall_seconds = 0;            ///< plan to last commit (consolidation included)
  double store_seconds = 0;           ///< rank 0 main thread time in commits and consolidation
  double consolidate_seconds = 0;
  std::vector<double> pair_seconds;  ///< per computed pair
  int ranks = 1;
  std::size_t threads_per_rank = 1;
  bool interrupted = false;
  std::vector<double> peak_rss_mb;  ///< per rank (rank 0 first)
};

/// Runs `plan` to completion (or to an interrupt) and returns the summary on rank 0; other ranks
/// return an empty summary. `store` is used on rank 0 only (pass nullptr elsewhere).
/// Collective: every rank of `session` must call it.
/// \throw IoError / StoreError (rank 0) when a commit fails; earlier batches stay committed
[[nodiscard]] RunSummary run_all_pairs(const MpiSession& session, storage::ResultStore* store, const ShardPlan& plan,
                                       std::uint64_t shape_count, const PairRunner& runner, const DispatchOptions& options,
                                       DynamicDispatch policy = {});

/// Peak resident set of this process, MiB (getrusage).
[[nodiscard]] double peak_rss_mb();

}  // namespace topomorph::scheduler
