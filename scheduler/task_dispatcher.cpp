// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: dynamic master/worker execution of a shard plan.
//
// Protocol (tags below). A worker whose queue runs low sends kTagResults — its thread count
// (uint32), then the outcomes finished since its last message — which doubles as the request for
// more work; rank 0 answers kTagShard (the task ids of one or more shards) or kTagStop. A stopped
// worker finishes its queue and sends kTagFinal with the last outcomes. Only the main thread of
// each rank calls MPI (MPI_THREAD_FUNNELED); the oneTBB threads of its LocalPool compute, so rank
// 0's main thread keeps answering workers and committing batches while its own pool computes.
#include "scheduler/task_dispatcher.h"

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
#include "scheduler/commit_writer.h"
#include "scheduler/interrupt.h"
#include "scheduler/local_executor.h"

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
constexpr int kTagFinal = 14;  ///< a stopped worker's last results; it sends nothing after

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// One task, timed.
TaskOutcome run_one(std::uint64_t id, const TaskFunction& task) {
  const auto t0 = Clock::now();
  TaskOutcome o = task(id);
  o.seconds = since(t0);
  o.task = id;
  return o;
}

/// This rank's compute: one long-running loop per oneTBB thread of the LocalExecutor pulls tasks
/// from a queue, so a slow task never holds the other threads at a barrier. The main thread feeds
/// tasks and collects outcomes (and alone talks MPI). Counters without a lock are main-thread only.
class LocalPool {
 public:
  LocalPool(const TaskFunction& task, const LocalExecutor& executor)
      : driver_([this, &task, &executor] {
          executor.for_each_index(executor.threads(), [this, &task](std::size_t) { loop(task); });
        }) {}
  ~LocalPool() {
    close();
    driver_.join();
  }
  LocalPool(const LocalPool&) = delete;
  LocalPool& operator=(const LocalPool&) = delete;

  void push(const std::vector<std::uint64_t>& tasks) {
    {
      std::lock_guard lock(mutex_);
      queue_.insert(queue_.end(), tasks.begin(), tasks.end());
    }
    outstanding_ += tasks.size();
    cv_.notify_all();
  }
  /// Tasks queued and not started yet.
  [[nodiscard]] std::size_t backlog() {
    std::lock_guard lock(mutex_);
    return queue_.size();
  }
  /// Forgets the tasks not started yet (an interrupt: they stay uncommitted for --resume).
  void drop_backlog() {
    std::lock_guard lock(mutex_);
    outstanding_ -= queue_.size();
    queue_.clear();
  }
  /// True when every pushed task has come back through take().
  [[nodiscard]] bool idle() const { return outstanding_ == 0; }
  /// Finished outcomes, waiting up to `wait` for the first one.
  std::vector<TaskOutcome> take(std::chrono::milliseconds wait) {
    std::unique_lock lock(mutex_);
    if (outstanding_ > 0) done_cv_.wait_for(lock, wait, [this] { return !results_.empty(); });
    std::vector<TaskOutcome> out = std::move(results_);
    results_.clear();
    outstanding_ -= out.size();
    return out;
  }

 private:
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  void loop(const TaskFunction& task) {
    while (true) {
      std::uint64_t k = 0;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [this] { return closed_ || !queue_.empty(); });
        if (queue_.empty()) return;  // closed
        k = queue_.front();
        queue_.pop_front();
      }
      TaskOutcome r = run_one(k, task);
      {
        std::lock_guard lock(mutex_);
        results_.push_back(std::move(r));
      }
      done_cv_.notify_all();
    }
  }
  std::mutex mutex_;
  std::condition_variable cv_, done_cv_;
  std::deque<std::uint64_t> queue_;
  std::vector<TaskOutcome> results_;
  std::size_t outstanding_ = 0;
  bool closed_ = false;
  std::thread driver_;  // last: starts once the members above exist
};

class MpiMaster {
 public:
  MpiMaster(const MpiSession& session, const ShardPlan& plan, std::uint64_t tasks_before, const TaskFunction& task,
            const CommitSink& sink, const DispatchOptions& options)
      : session_(session), plan_(plan), tasks_before_(tasks_before), task_(task), sink_(sink), options_(options) {}

  RunSummary run() {
    const auto start = Clock::now();
    RunSummary s;
    s.tasks_total = plan_.task_total;
    s.tasks_before = tasks_before_;
    s.tasks_planned = plan_.task_planned;
    s.ranks = session_.size();
    const LocalExecutor executor(options_.threads);
    s.threads_per_rank = executor.threads();
    ProgressReporter progress(plan_.task_total, s.tasks_before, options_.progress);
    const int workers = session_.is_active() ? session_.size() - 1 : 0;
    int finished = 0;  // workers whose final results arrived
    std::size_t next = 0;
    // Keep a couple of tasks per thread queued so no thread waits for the main loop.
    const std::size_t low = 2 * executor.threads();
    last_commit_ = Clock::now();
    CommitWriter writer(sink_);
    writer_ = &writer;
    {
      LocalPool local(task_, executor);
      while (true) {
        if (interrupt_requested() && !s.interrupted) {
          s.interrupted = true;
          local.drop_backlog();
          spdlog::warn("signal {}: finishing the {} in flight, committing, then stopping (rerun with --resume)",
                       interrupt_signal(), options_.progress.unit);
        }
        // Rank 0 computes too, whenever its own queue runs low.
        while (!s.interrupted && next < plan_.shards.size() && local.backlog() < low) local.push(plan_.shards[next++].tasks);
        bool progressed = false;
        if (workers > finished) progressed = serve_workers(next, s.interrupted, finished);
        for (auto& r : local.take(std::chrono::milliseconds(progressed ? 0 : 2))) pending_.push_back(std::move(r));
        writer.check();
        maybe_commit(s, false);
        progress.update(writer.committed_tasks() + writer.queued_tasks() + pending_.size());
        const bool left = !s.interrupted && next < plan_.shards.size();
        if (!left && local.idle() && finished == workers) break;
      }
    }
    maybe_commit(s, true);
    const auto wait_start = Clock::now();
    writer.drain();
    s.store_wait_seconds = since(wait_start);
    // A signal while the last batches were being written: they are durable now, but the run stops
    // here as interrupted (no consolidation; --resume finishes it), as it did when commits were
    // synchronous and the signal found tasks still in flight.
    if (interrupt_requested() && !s.interrupted) {
      s.interrupted = true;
      spdlog::warn("signal {}: the {} computed are committed; stopping before consolidation (rerun with --resume)",
                   interrupt_signal(), options_.progress.unit);
    }
    s.tasks_done = writer.committed_tasks();
    s.store_seconds = writer.sink_seconds();
    s.store_cpu_seconds = writer.sink_cpu_seconds();
    writer_ = nullptr;
    progress.finish();
    s.wall_seconds = since(start);
    return s;
  }

 private:
  /// Answers every waiting worker; true when any message was handled.
  bool serve_workers(std::size_t& next, bool interrupted, int& finished) {
    bool any = false;
    while (true) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (flag == 0) return any;
      any = true;
      int bytes = 0;
      MPI_Get_count(&status, MPI_BYTE, &bytes);
      std::string buffer(static_cast<std::size_t>(bytes), '\0');
      MPI_Recv(buffer.data(), bytes, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      std::uint32_t threads = 1;  // message = worker's thread count, then its encoded results
      if (buffer.size() >= sizeof threads) std::memcpy(&threads, buffer.data(), sizeof threads);
      if (buffer.size() > sizeof threads) incoming_.push_back(decode_outcomes(std::string_view(buffer).substr(sizeof threads)));
      if (status.MPI_TAG == kTagFinal) {
        ++finished;
      } else if (!interrupted && next < plan_.shards.size()) {
        const auto tasks = take_job(next, threads);
        MPI_Send(tasks.data(), static_cast<int>(tasks.size()), MPI_UINT64_T, status.MPI_SOURCE, kTagShard, MPI_COMM_WORLD);
      } else {
        MPI_Send(nullptr, 0, MPI_BYTE, status.MPI_SOURCE, kTagStop, MPI_COMM_WORLD);
      }
    }
  }

  /// The next shards in plan order, at least one, until the job has 2 tasks per thread of the
  /// asking rank (fewer round trips for ranks with many threads).
  std::vector<std::uint64_t> take_job(std::size_t& next, std::size_t threads) const {
    std::vector<std::uint64_t> job;
    do {
      const auto& tasks = plan_.shards[next++].tasks;
      job.insert(job.end(), tasks.begin(), tasks.end());
    } while (next < plan_.shards.size() && job.size() < 2 * std::max<std::size_t>(threads, 1));
    return job;
  }

  void maybe_commit(RunSummary& s, bool final) {
    for (auto& batch : incoming_)
      for (auto& r : batch) pending_.push_back(std::move(r));
    incoming_.clear();
    if (pending_.empty()) return;
    if (!final && pending_.size() < options_.commit_tasks && since(last_commit_) < options_.commit_seconds) return;
    std::vector<TaskOutcome> batch;
    batch.reserve(pending_.size());
    for (auto& r : pending_) {
      s.task_seconds.push_back(r.seconds);
      if (!r.ok) {
        ++s.tasks_failed;
        if (s.failures.size() < 20) s.failures.push_back(r.error);
      }
      batch.push_back(std::move(r));
    }
    pending_.clear();
    writer_->submit(std::move(batch));  // written and made durable on the writer thread
    last_commit_ = Clock::now();
  }

  const MpiSession& session_;
  const ShardPlan& plan_;
  std::uint64_t tasks_before_;
  const TaskFunction& task_;
  const CommitSink& sink_;
  const DispatchOptions& options_;
  std::vector<TaskOutcome> pending_;
  std::vector<std::vector<TaskOutcome>> incoming_;
  Clock::time_point last_commit_;
  CommitWriter* writer_ = nullptr;  ///< run()'s writer thread while it runs
};

/// Sends `message` to rank 0 and waits for the send to complete by polling with short sleeps: a
/// blocking MPI_Send of a message above the eager limit (a path's in-between graphs) spins in
/// Open MPI's progress loop until rank 0 takes it, on the core the rank's pool computes on.
void send_gently(const std::string& message, int tag) {
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Isend(message.data(), static_cast<int>(message.size()), MPI_BYTE, 0, tag, MPI_COMM_WORLD, &request);
  for (int flag = 0; MPI_Test(&request, &flag, MPI_STATUS_IGNORE), flag == 0;)
    std::this_thread::sleep_for(std::chrono::microseconds(100));
}

class MpiWorker {
 public:
  MpiWorker(const TaskFunction& task, const DispatchOptions& options) : task_(task), options_(options) {}

  void run() {
    const LocalExecutor executor(options_.threads);
    const auto threads = static_cast<std::uint32_t>(executor.threads());
    const std::string header(reinterpret_cast<const char*>(&threads), sizeof threads);
    const std::size_t low = 3 * executor.threads();
    LocalPool pool(task_, executor);
    std::vector<TaskOutcome> done;
    bool stopped = false;
    while (true) {
      const bool hungry = !stopped && pool.backlog() < low;
      for (auto& r : pool.take(std::chrono::milliseconds(hungry ? 0 : 5))) done.push_back(std::move(r));
      if (hungry) {
        // Outcomes so far travel with the request for more work.
        const std::string message = header + (done.empty() ? std::string() : encode_outcomes(done));
        done.clear();
        send_gently(message, kTagResults);
        // Open MPI's blocking probe spins a core; poll gently so the pool's threads keep theirs.
        MPI_Status status;
        for (int flag = 0; MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), flag == 0;)
          std::this_thread::sleep_for(std::chrono::microseconds(100));
        if (status.MPI_TAG == kTagStop) {
          MPI_Recv(nullptr, 0, MPI_BYTE, 0, kTagStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          stopped = true;
        } else {
          int count = 0;
          MPI_Get_count(&status, MPI_UINT64_T, &count);
          std::vector<std::uint64_t> tasks(static_cast<std::size_t>(count));
          MPI_Recv(tasks.data(), count, MPI_UINT64_T, 0, kTagShard, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          pool.push(tasks);
        }
      }
      if (stopped && pool.idle()) {
        const std::string message = header + (done.empty() ? std::string() : encode_outcomes(done));
        send_gently(message, kTagFinal);
        return;
      }
    }
  }

 private:
  const TaskFunction& task_;
  const DispatchOptions& options_;
};

}  // namespace

RunSummary run_tasks(const MpiSession& session, const ShardPlan& plan, std::uint64_t tasks_before, const TaskFunction& task,
                     const CommitSink& sink, const DispatchOptions& options, DynamicDispatch /*policy*/) {
  RunSummary summary;
  if (session.is_master()) {
    TOPOMORPH_CHECK(static_cast<bool>(sink), "rank 0 needs a commit sink");
    summary = MpiMaster(session, plan, tasks_before, task, sink, options).run();
  } else {
    MpiWorker(task, options).run();
  }
  summary.peak_rss_mb = session.gather(peak_rss_mb());
  return summary;
}

}  // namespace topomorph::scheduler
