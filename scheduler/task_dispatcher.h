// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: running a ShardPlan across MPI ranks with oneTBB inside each rank (*how* a plan runs),
// for every run kind. Dynamic master/worker (DynamicDispatch): rank 0 hands out shards on demand to
// whichever rank asks (MPI_ANY_SOURCE), computes shards itself on its own oneTBB arena, and alone
// passes finished tasks to the commit sink (the single writer of the store). Without MPI the same
// code runs with rank 0 alone. The sink runs on rank 0's writer thread (commit_writer.h), batch
// after batch, while the main thread keeps dispatching. Tasks are 64-bit ids in, encoded records out (task_outcome.h): the
// dispatcher knows nothing of shapes, pairs or store rows.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scheduler/mpi_session.h"
#include "scheduler/progress.h"
#include "scheduler/shard_plan.h"
#include "scheduler/task_outcome.h"

namespace topomorph::scheduler {

/// Shards go to ranks in plan order as ranks ask for work.
struct DynamicDispatch {};

struct DispatchOptions {
  std::size_t threads = 0;         ///< oneTBB threads per rank; 0 = every core of the affinity mask
  std::size_t commit_tasks = 256;  ///< tasks per committed batch (at most; a batch also closes on time)
  double commit_seconds = 10.0;    ///< a non-empty batch is committed at least this often
  ProgressReporter::Options progress;
};

/// What a run did, for the final summary and the benchmarks.
struct RunSummary {
  std::uint64_t tasks_total = 0;   ///< tasks of the whole run
  std::uint64_t tasks_before = 0;  ///< already committed when the run started
  std::uint64_t tasks_planned = 0;
  std::uint64_t tasks_done = 0;  ///< computed and committed by this run
  std::uint64_t tasks_failed = 0;
  std::vector<std::string> failures;  ///< first messages of failed tasks
  double wall_seconds = 0;            ///< dispatch start to last commit
  double store_seconds = 0;           ///< wall time of rank 0's writer thread in the commit sink (overlaps compute)
  double store_cpu_seconds = 0;       ///< CPU time of that thread in the sink (getrusage RUSAGE_THREAD)
  double store_wait_seconds = 0;      ///< after the last task: rank 0 waiting for the batches still being written
  std::vector<double> task_seconds;   ///< per computed task
  int ranks = 1;
  std::size_t threads_per_rank = 1;
  bool interrupted = false;
  std::vector<double> peak_rss_mb;  ///< per rank (rank 0 first)
  /// Per rank (rank 0 first): CPU seconds of the process during the run (every thread: compute,
  /// dispatch, MPI, rank 0's writer), and seconds its compute threads waited for work (summed
  /// over threads: the start, slow replies, the end) — the two ways a rank falls short of its cores.
  std::vector<double> cpu_seconds, idle_seconds;
};

/// Runs `plan` to completion (or to an interrupt: the tasks in flight are finished and committed)
/// and returns the summary on rank 0; other ranks return an empty summary. `sink` is called on
/// rank 0 only (others may pass an empty function); `tasks_before` is what the store already holds.
/// Collective: every rank of `session` must call it.
/// \throw whatever the sink throws (rank 0); earlier batches stay committed
[[nodiscard]] RunSummary run_tasks(const MpiSession& session, const ShardPlan& plan, std::uint64_t tasks_before,
                                   const TaskFunction& task, const CommitSink& sink, const DispatchOptions& options,
                                   DynamicDispatch policy = {});

/// Peak resident set of this process, MiB (getrusage).
[[nodiscard]] double peak_rss_mb();
/// CPU seconds (user + system, every thread) of this process so far (getrusage).
[[nodiscard]] double process_cpu_seconds();

/// Tasks rank 0 hands a rank with `threads` compute threads per request (guided self-scheduling):
/// a quarter of the remaining tasks' share per thread of all ranks (`threads_total`), bounded to
/// lo..4·lo tasks per thread of the asking rank, lo = max(2, ⌈10 ms / task_seconds⌉) — big jobs
/// early (few messages), small ones at the end (a short tail), and never less than 10 ms of work
/// per thread, so a rank does not ask every millisecond through a run of cheap tasks.
/// `task_seconds`: the recent mean seconds per task (0 = not known yet: lo = 2).
/// \post 2·threads ≤ result ≤ 8·threads when task_seconds is 0 or ≥ 5 ms (threads ≥ 1)
[[nodiscard]] std::size_t dispatch_job_size(std::uint64_t remaining, std::size_t threads, std::size_t threads_total,
                                            double task_seconds = 0.0);

/// Tasks a worker rank keeps queued per request: it asks for more work when fewer than this are
/// queued and not started, so the reply (rank 0 answers within a few ms) arrives before its pool
/// runs dry — at least 2 per thread and at least 10 ms of work per thread at `task_seconds` (the
/// recent mean seconds per task; 0 = not known yet).
[[nodiscard]] std::size_t queue_low_water(std::size_t threads, double task_seconds);

/// At the end of a run (no shard left to hand out), the tasks rank 0 gives an asking worker from
/// its own pool's queue (`backlog` tasks queued, not started, on `local_threads` threads): the
/// worker's share by threads, rounded down, as its last tasks (it stops after them: one reply, no
/// further round trips), so both finish at about the same time instead of the worker stopping while
/// rank 0 still holds several tasks. 0 = the worker is told to stop.
[[nodiscard]] std::size_t backlog_share(std::size_t backlog, std::size_t worker_threads, std::size_t local_threads);

/// Running mean of the seconds per task that job sizes and low-water marks follow (exponential,
/// weight 1/8 per task): task costs change from one pair to the next.
[[nodiscard]] double update_task_seconds(double mean, double seconds);

}  // namespace topomorph::scheduler
