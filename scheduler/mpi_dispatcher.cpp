// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: dynamic master/worker all-pairs execution.
//
// Protocol (tags below). A worker sends kTagResults — its thread count (uint32), then its previous
// job's encoded results (none at first) — which doubles as the request for more work; rank 0
// answers kTagShard (the pair indices of one or more shards) or kTagStop. Only the main thread of
// each rank calls MPI (MPI_THREAD_FUNNELED). Rank 0's own compute runs on a helper thread that
// hands results back through a mutex-guarded slot, so the main thread keeps answering workers and
// committing batches while it computes.
#include "scheduler/mpi_dispatcher.h"

#include <fmt/format.h>
#include <mpi.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "core/common/errors.h"
#include "scheduler/interrupt.h"
#include "scheduler/local_executor.h"
#include "scheduler/pair_codec.h"

namespace topomorph::scheduler {

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

namespace {

constexpr int kTagResults = 11;
constexpr int kTagShard = 12;
constexpr int kTagStop = 13;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// One shard on this rank's oneTBB arena, results in shard order.
std::vector<storage::PairResult> compute_shard(const std::vector<std::uint64_t>& pairs, std::uint64_t n, const PairRunner& runner,
                                               const LocalExecutor& executor) {
  return executor.map(pairs, [&](const std::uint64_t& k) {
    const auto [i, j] = storage::pair_at(k, n);
    const auto t0 = Clock::now();
    storage::PairResult r = runner(k, i, j);
    r.seconds = since(t0);
    r.source = i;
    r.target = j;
    return r;
  });
}

/// Rank 0's own compute thread: takes one shard at a time.
class LocalCompute {
 public:
  LocalCompute(std::uint64_t n, const PairRunner& runner, const LocalExecutor& executor)
      : thread_([this, n, &runner, &executor] { loop(n, runner, executor); }) {}
  ~LocalCompute() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  [[nodiscard]] bool busy() const { return busy_; }
  void submit(std::vector<std::uint64_t> pairs) {
    {
      std::lock_guard lock(mutex_);
      job_ = std::move(pairs);
      busy_ = true;
    }
    cv_.notify_all();
  }
  /// Waits up to `wait` for the current shard; returns its results when done.
  std::optional<std::vector<storage::PairResult>> take(std::chrono::milliseconds wait) {
    std::unique_lock lock(mutex_);
    done_cv_.wait_for(lock, wait, [this] { return result_.has_value(); });
    if (!result_) return std::nullopt;
    auto out = std::move(result_);
    result_.reset();
    busy_ = false;
    return out;
  }

 private:
  void loop(std::uint64_t n, const PairRunner& runner, const LocalExecutor& executor) {
    while (true) {
      std::vector<std::uint64_t> job;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [this] { return stop_ || job_.has_value(); });
        if (stop_) return;
        job = std::move(*job_);
        job_.reset();
      }
      auto results = compute_shard(job, n, runner, executor);
      {
        std::lock_guard lock(mutex_);
        result_ = std::move(results);
      }
      done_cv_.notify_all();
    }
  }
  std::mutex mutex_;
  std::condition_variable cv_, done_cv_;
  std::optional<std::vector<std::uint64_t>> job_;
  std::optional<std::vector<storage::PairResult>> result_;
  bool busy_ = false;  // main thread only
  bool stop_ = false;
  std::thread thread_;
};

class MpiMaster {
 public:
  MpiMaster(const MpiSession& session, storage::ResultStore& store, const ShardPlan& plan, std::uint64_t n,
            const PairRunner& runner, const DispatchOptions& options)
      : session_(session), store_(store), plan_(plan), n_(n), runner_(runner), options_(options) {}

  RunSummary run() {
    const auto start = Clock::now();
    RunSummary s;
    s.pairs_total = plan_.pair_total;
    s.pairs_before = store_.committed_count();
    s.pairs_planned = plan_.pair_planned;
    s.ranks = session_.size();
    const LocalExecutor executor(options_.threads);
    s.threads_per_rank = executor.threads();
    ProgressReporter progress(plan_.pair_total, s.pairs_before, options_.progress);
    const int workers = session_.is_active() ? session_.size() - 1 : 0;
    int stopped = 0;
    std::size_t next = 0;
    last_commit_ = Clock::now();
    {
      LocalCompute local(n_, runner_, executor);
      while (true) {
        if (interrupt_requested() && !s.interrupted) {
          s.interrupted = true;
          spdlog::warn("signal {}: finishing the shards in flight, committing, then stopping (rerun with --resume)",
                       interrupt_signal());
        }
        const bool more = !s.interrupted && next < plan_.shards.size();
        // Rank 0 computes whenever it is idle.
        if (!local.busy() && more) local.submit(take_job(next, executor.threads()));
        bool progressed = false;
        if (workers > stopped) progressed = serve_workers(next, s.interrupted, stopped);
        if (auto results = local.take(std::chrono::milliseconds(progressed ? 0 : 2))) accept(std::move(*results), s);
        maybe_commit(s, false);
        progress.update(s.pairs_done + pending_.size());
        const bool left = !s.interrupted && next < plan_.shards.size();
        if (!left && !local.busy() && stopped == workers) break;
      }
    }
    maybe_commit(s, true);
    progress.finish();
    if (!s.interrupted && options_.consolidate) {
      const auto t0 = Clock::now();
      store_.consolidate({since(start), static_cast<std::uint32_t>(s.ranks), static_cast<std::uint32_t>(s.threads_per_rank)});
      s.consolidate_seconds = since(t0);
      s.store_seconds += s.consolidate_seconds;
    }
    s.wall_seconds = since(start);
    return s;
  }

 private:
  /// Answers every waiting worker; true when any message was handled.
  bool serve_workers(std::size_t& next, bool interrupted, int& stopped) {
    bool any = false;
    while (true) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagResults, MPI_COMM_WORLD, &flag, &status);
      if (flag == 0) return any;
      any = true;
      int bytes = 0;
      MPI_Get_count(&status, MPI_BYTE, &bytes);
      std::string buffer(static_cast<std::size_t>(bytes), '\0');
      MPI_Recv(buffer.data(), bytes, MPI_BYTE, status.MPI_SOURCE, kTagResults, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      std::uint32_t threads = 1;  // message = worker's thread count, then its encoded results
      if (buffer.size() >= sizeof threads) std::memcpy(&threads, buffer.data(), sizeof threads);
      if (buffer.size() > sizeof threads) incoming_.push_back(decode_results(buffer.substr(sizeof threads)));
      if (!interrupted && next < plan_.shards.size()) {
        const auto pairs = take_job(next, threads);
        MPI_Send(pairs.data(), static_cast<int>(pairs.size()), MPI_UINT64_T, status.MPI_SOURCE, kTagShard, MPI_COMM_WORLD);
      } else {
        MPI_Send(nullptr, 0, MPI_BYTE, status.MPI_SOURCE, kTagStop, MPI_COMM_WORLD);
        ++stopped;
      }
    }
  }

  /// The next shards in plan order, at least one, until the job has 4 pairs per thread: a job
  /// ends with a barrier (the slowest pair), so a rank with many threads gets several shards.
  std::vector<std::uint64_t> take_job(std::size_t& next, std::size_t threads) const {
    std::vector<std::uint64_t> job;
    do {
      const auto& pairs = plan_.shards[next++].pairs;
      job.insert(job.end(), pairs.begin(), pairs.end());
    } while (next < plan_.shards.size() && job.size() < 4 * std::max<std::size_t>(threads, 1));
    return job;
  }

  void accept(std::vector<storage::PairResult> results, RunSummary& s) {
    for (auto& r : results) pending_.push_back(std::move(r));
    (void)s;
  }

  void maybe_commit(RunSummary& s, bool final) {
    for (auto& batch : incoming_)
      for (auto& r : batch) pending_.push_back(std::move(r));
    incoming_.clear();
    if (pending_.empty()) return;
    if (!final && pending_.size() < options_.commit_pairs && since(last_commit_) < options_.commit_seconds) return;
    const auto t0 = Clock::now();
    std::vector<storage::PairResult> batch;
    batch.reserve(pending_.size());
    for (auto& r : pending_) {
      s.pair_seconds.push_back(r.seconds);
      if (!r.ok) {
        ++s.pairs_failed;
        if (s.failures.size() < 20) s.failures.push_back(r.error);
      }
      batch.push_back(std::move(r));
    }
    pending_.clear();
    const std::size_t count = batch.size();
    store_.commit(std::move(batch));
    s.pairs_done += count;
    s.store_seconds += since(t0);
    last_commit_ = Clock::now();
  }

  const MpiSession& session_;
  storage::ResultStore& store_;
  const ShardPlan& plan_;
  std::uint64_t n_;
  const PairRunner& runner_;
  const DispatchOptions& options_;
  std::vector<storage::PairResult> pending_;
  std::vector<std::vector<storage::PairResult>> incoming_;
  Clock::time_point last_commit_;
};

class MpiWorker {
 public:
  MpiWorker(std::uint64_t n, const PairRunner& runner, const DispatchOptions& options)
      : n_(n), runner_(runner), options_(options) {}

  void run() {
    const LocalExecutor executor(options_.threads);
    const auto threads = static_cast<std::uint32_t>(executor.threads());
    const std::string header(reinterpret_cast<const char*>(&threads), sizeof threads);
    std::string results = header;  // the first request carries no results
    while (true) {
      MPI_Send(results.data(), static_cast<int>(results.size()), MPI_BYTE, 0, kTagResults, MPI_COMM_WORLD);
      MPI_Status status;
      MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
      int count = 0;
      if (status.MPI_TAG == kTagStop) {
        MPI_Recv(nullptr, 0, MPI_BYTE, 0, kTagStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        return;
      }
      MPI_Get_count(&status, MPI_UINT64_T, &count);
      std::vector<std::uint64_t> pairs(static_cast<std::size_t>(count));
      MPI_Recv(pairs.data(), count, MPI_UINT64_T, 0, kTagShard, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      results = header + encode_results(compute_shard(pairs, n_, runner_, executor));
    }
  }

 private:
  std::uint64_t n_;
  const PairRunner& runner_;
  const DispatchOptions& options_;
};

}  // namespace

RunSummary run_all_pairs(const MpiSession& session, storage::ResultStore* store, const ShardPlan& plan, std::uint64_t shape_count,
                         const PairRunner& runner, const DispatchOptions& options, DynamicDispatch /*policy*/) {
  RunSummary summary;
  if (session.is_master()) {
    TOPOMORPH_CHECK(store != nullptr, "rank 0 needs the result store");
    summary = MpiMaster(session, *store, plan, shape_count, runner, options).run();
  } else {
    MpiWorker(shape_count, runner, options).run();
  }
  summary.peak_rss_mb = session.gather(peak_rss_mb());
  return summary;
}

}  // namespace topomorph::scheduler
