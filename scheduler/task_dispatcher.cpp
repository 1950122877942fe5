// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: dynamic master/worker execution of a shard plan.
//
// Protocol (tags below). A worker whose queue runs low (queue_low_water: fewer than 2 tasks and
// 10 ms of work per thread not started) sends kTagResults — its thread count (uint32), then the
// outcomes finished since its last message — which doubles as the request for more work; rank 0
// answers kTagShard (the task ids of one or more shards, dispatch_job_size tasks) or, once every
// shard is out, kTagLastShard (the worker's share of rank 0's own queue, backlog_share, so the
// ranks finish together; the worker stops after them, asking no more) or kTagStop. One request is out at a time, and the worker
// keeps computing its queue while it waits (no rank idles for a round trip); between requests it
// sends its finished outcomes as kTagResultsOnly, which rank 0 does not answer. A stopped
// worker finishes its queue and sends kTagFinal with the last outcomes. Only the main thread of
// each rank calls MPI (MPI_THREAD_FUNNELED); the oneTBB threads of its LocalPool compute, so rank
// 0's main thread keeps answering workers and committing batches while its own pool computes.
#include "scheduler/task_dispatcher.h"

#include <fmt/format.h>
#include <mpi.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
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
constexpr int kTagFinal = 14;        ///< a stopped worker's last results; it sends nothing after
constexpr int kTagResultsOnly = 15;  ///< results without a request for work (rank 0 does not answer)
constexpr int kTagLastShard = 16;    ///< the worker's last tasks (its share of rank 0's queue), then stop

/// Rank 0's main loop checks for worker messages at least this often (ms) while workers run.
constexpr int kMasterPollMs = 5;
/// Without workers, its wait for its own pool's next result (ms; interrupts are seen as often).
constexpr int kLocalWaitMs = 50;
/// A worker with a request out checks for the reply this often (ms); otherwise it wakes for each
/// finished task, or after kWorkerIdleMs.
constexpr int kWorkerReplyPollMs = 1;
constexpr int kWorkerIdleMs = 50;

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
  /// Removes up to `n` tasks not started yet from the back of the queue (another rank computes
  /// them) and returns them in plan order.
  std::vector<std::uint64_t> take_back(std::size_t n) {
    std::lock_guard lock(mutex_);
    n = std::min(n, queue_.size());
    std::vector<std::uint64_t> tasks(queue_.end() - static_cast<std::ptrdiff_t>(n), queue_.end());
    queue_.erase(queue_.end() - static_cast<std::ptrdiff_t>(n), queue_.end());
    outstanding_ -= n;
    return tasks;
  }
  /// True when every pushed task has come back through take().
  [[nodiscard]] bool idle() const { return outstanding_ == 0; }
  /// Seconds the pool's threads waited for work so far (queue empty, pool open), summed over
  /// threads: what the dispatcher failed to feed them (the start, the end, slow replies).
  [[nodiscard]] double idle_seconds() {
    std::lock_guard lock(mutex_);
    // The waits that are still going count up to now.
    return idle_seconds_ + static_cast<double>(waiting_) * since(epoch_) - waiting_since_sum_;
  }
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
        if (!closed_ && queue_.empty()) {
          const double t0 = since(epoch_);
          ++waiting_;
          waiting_since_sum_ += t0;
          cv_.wait(lock, [this] { return closed_ || !queue_.empty(); });
          --waiting_;
          waiting_since_sum_ -= t0;
          idle_seconds_ += since(epoch_) - t0;
        }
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
  const Clock::time_point epoch_ = Clock::now();
  double idle_seconds_ = 0;       ///< finished waits for work
  std::size_t waiting_ = 0;       ///< threads waiting for work now
  double waiting_since_sum_ = 0;  ///< sum of their wait starts, seconds since epoch_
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
    local_threads_ = executor.threads();
    threads_total_ = executor.threads() * static_cast<std::size_t>(std::max(session_.size(), 1));
    ProgressReporter progress(plan_.task_total, s.tasks_before, options_.progress);
    const int workers = session_.is_active() ? session_.size() - 1 : 0;
    int finished = 0;  // workers whose final results arrived
    std::size_t next = 0;
    // Keep a few tasks per thread queued so no thread waits for the main loop (which may be
    // receiving a worker's results or be descheduled on a loaded node for a task's length).
    const std::size_t low = 3 * executor.threads();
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
        while (!s.interrupted && next < plan_.shards.size() && local.backlog() < low) {
          handed_out_ += plan_.shards[next].tasks.size();
          local.push(plan_.shards[next++].tasks);
        }
        bool progressed = false;
        if (workers > finished) progressed = serve_workers(local, next, s.interrupted, finished);
        // Workers ask while they still hold a few tasks (MpiWorker), so a reply a few ms late never
        // leaves them idle; without workers only this rank's pool wakes the loop.
        const auto wait = progressed ? std::chrono::milliseconds(0)
                                     : std::chrono::milliseconds(workers > finished ? kMasterPollMs : kLocalWaitMs);
        for (auto& r : local.take(wait)) {
          task_seconds_ = update_task_seconds(task_seconds_, r.seconds);
          pending_.push_back(std::move(r));
        }
        writer.check();
        maybe_commit(s, false);
        progress.update(writer.committed_tasks() + writer.queued_tasks() + pending_.size());
        const bool left = !s.interrupted && next < plan_.shards.size();
        if (!left && local.idle() && finished == workers) break;
      }
      idle_seconds_ = local.idle_seconds();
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
  /// Answers every waiting worker; true when any message was handled. Once the plan is handed out,
  /// a worker that asks gets its share of `local`'s queue (backlog_share) as its last tasks.
  bool serve_workers(LocalPool& local, std::size_t& next, bool interrupted, int& finished) {
    bool any = false;
    while (true) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (flag == 0) return any;
      any = true;
      int bytes = 0;
      MPI_Get_count(&status, MPI_BYTE, &bytes);
      std::string& buffer = receive_buffer_;  // kept between messages: no fresh pages per message
      buffer.resize(static_cast<std::size_t>(bytes));
      MPI_Recv(buffer.data(), bytes, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      std::uint32_t threads = 1;  // message = worker's thread count, then its encoded results
      if (buffer.size() >= sizeof threads) std::memcpy(&threads, buffer.data(), sizeof threads);
      if (buffer.size() > sizeof threads) {
        incoming_.push_back(decode_outcomes(std::string_view(buffer).substr(sizeof threads)));
        for (const TaskOutcome& r : incoming_.back()) task_seconds_ = update_task_seconds(task_seconds_, r.seconds);
      }
      if (status.MPI_TAG == kTagFinal) {
        ++finished;
      } else if (status.MPI_TAG == kTagResultsOnly) {
        // no answer: the worker did not ask for work
      } else {
        std::vector<std::uint64_t> tasks;
        int tag = kTagShard;
        if (!interrupted && next < plan_.shards.size()) {
          tasks = take_job(next, threads);
        } else if (!interrupted) {
          tasks = local.take_back(backlog_share(local.backlog(), threads, local_threads_));
          tag = kTagLastShard;
        }
        if (tasks.empty()) {
          MPI_Send(nullptr, 0, MPI_BYTE, status.MPI_SOURCE, kTagStop, MPI_COMM_WORLD);
        } else {
          MPI_Send(tasks.data(), static_cast<int>(tasks.size()), MPI_UINT64_T, status.MPI_SOURCE, tag, MPI_COMM_WORLD);
        }
      }
    }
  }

  /// The next shards in plan order, at least one, until the job has job_size(...) tasks.
  std::vector<std::uint64_t> take_job(std::size_t& next, std::size_t threads) {
    const std::size_t want = dispatch_job_size(plan_.task_planned - handed_out_, threads, threads_total_, task_seconds_);
    std::vector<std::uint64_t> job;
    do {
      const auto& tasks = plan_.shards[next++].tasks;
      job.insert(job.end(), tasks.begin(), tasks.end());
    } while (next < plan_.shards.size() && job.size() < want);
    handed_out_ += job.size();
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
  std::string receive_buffer_;
  std::uint64_t handed_out_ = 0;   ///< planned tasks given to a pool (this rank's or a worker's)
  std::size_t threads_total_ = 1;  ///< compute threads of all ranks (rank 0's threads × ranks)
  std::size_t local_threads_ = 1;  ///< rank 0's compute threads
  double task_seconds_ = 0;        ///< running mean seconds per task (update_task_seconds)

 public:
  double idle_seconds_ = 0;  ///< rank 0's pool waiting for work (LocalPool::idle_seconds)
};

/// One message to rank 0 in flight (MPI_Isend), its bytes kept until it completes; tested without
/// blocking (a blocking MPI_Send of a message above the eager limit, a path's in-between graphs,
/// spins in Open MPI's progress loop until rank 0 takes it, on the core the rank's pool computes on).
class GentleSend {
 public:
  GentleSend() = default;
  GentleSend(const GentleSend&) = delete;
  GentleSend& operator=(const GentleSend&) = delete;
  ~GentleSend() { wait(); }
  /// \pre done()
  void start(std::string message, int tag) {
    bytes_ = std::move(message);
    MPI_Isend(bytes_.data(), static_cast<int>(bytes_.size()), MPI_BYTE, 0, tag, MPI_COMM_WORLD, &request_);
  }
  /// True when nothing is in flight (tests the send in flight once).
  bool done() {
    if (request_ == MPI_REQUEST_NULL) return true;
    int flag = 0;
    MPI_Test(&request_, &flag, MPI_STATUS_IGNORE);  // sets request_ to MPI_REQUEST_NULL when complete
    if (flag != 0) std::string().swap(bytes_);      // a message may be megabytes: not kept till the next
    return flag != 0;
  }
  /// Waits for the send in flight, polling with short sleeps.
  void wait() {
    while (!done()) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }

 private:
  std::string bytes_;
  MPI_Request request_ = MPI_REQUEST_NULL;
};

/// A worker rank. It asks for more work (sending the outcomes finished so far) while its pool still
/// holds queue_low_water tasks (2 per thread, more when tasks are cheap), so the reply arrives
/// before the pool runs dry; between requests it
/// sleeps until a task finishes. Nothing polls MPI in a tight loop.
class MpiWorker {
 public:
  MpiWorker(const TaskFunction& task, const DispatchOptions& options) : task_(task), options_(options) {}

  /// Runs until rank 0 says stop and the pool is empty; returns the pool's idle seconds.
  double run() {
    const LocalExecutor executor(options_.threads);
    const auto threads = static_cast<std::uint32_t>(executor.threads());
    const std::string header(reinterpret_cast<const char*>(&threads), sizeof threads);
    LocalPool pool(task_, executor);
    double task_seconds = 0;  // running mean of this rank's tasks: sets how much it keeps queued
    GentleSend send;
    std::vector<TaskOutcome> done;
    bool stopped = false, asked = false;  // asked: a request is out and its reply has not come
    while (true) {
      if (asked) {
        int flag = 0;
        MPI_Status status;
        MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
        if (flag != 0) {
          asked = false;
          if (status.MPI_TAG == kTagStop) {
            MPI_Recv(nullptr, 0, MPI_BYTE, 0, kTagStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            stopped = true;
          } else {
            int count = 0;
            MPI_Get_count(&status, MPI_UINT64_T, &count);
            std::vector<std::uint64_t> tasks(static_cast<std::size_t>(count));
            MPI_Recv(tasks.data(), count, MPI_UINT64_T, 0, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            pool.push(tasks);
            stopped = status.MPI_TAG == kTagLastShard;
          }
        }
      }
      const std::size_t low = queue_low_water(executor.threads(), task_seconds);
      if (!stopped && !asked && pool.backlog() < low && send.done()) {
        // Outcomes so far travel with the request for more work.
        send.start(done.empty() ? header : encode_outcomes(done, header), kTagResults);
        done.clear();
        asked = true;
      } else if (done.size() >= 2 * executor.threads() && send.done()) {
        // Between requests (a big job), outcomes go as they finish, 2 per thread at a time: a
        // worker holds few paths' graphs, and rank 0 commits them without waiting for the job.
        send.start(encode_outcomes(done, header), kTagResultsOnly);
        done.clear();
      }
      if (stopped && pool.idle()) {
        send.wait();
        send.start(done.empty() ? header : encode_outcomes(done, header), kTagFinal);
        send.wait();
        return pool.idle_seconds();
      }
      const int wait_ms = asked ? kWorkerReplyPollMs : kWorkerIdleMs;
      for (auto& r : pool.take(std::chrono::milliseconds(wait_ms))) {
        task_seconds = update_task_seconds(task_seconds, r.seconds);
        done.push_back(std::move(r));
      }
    }
  }

 private:
  const TaskFunction& task_;
  const DispatchOptions& options_;
};

}  // namespace

namespace {
/// Work a job gives each thread at least, and a worker keeps queued per thread when it asks (s):
/// rank 0 answers within kMasterPollMs, so this covers a reply with room to spare.
constexpr double kMinWorkSeconds = 0.010;
/// Tasks per thread that hold kMinWorkSeconds of work at `task_seconds` (at least 2; capped so
/// a run of near-free tasks, e.g. failed ones, does not hand out a whole pair at once).
std::size_t tasks_for_min_work(double task_seconds) {
  if (!(task_seconds > 0)) return 2;
  const double tasks = std::ceil(kMinWorkSeconds / task_seconds);
  return static_cast<std::size_t>(std::clamp(tasks, 2.0, 64.0));
}
}  // namespace

std::size_t dispatch_job_size(std::uint64_t remaining, std::size_t threads, std::size_t threads_total, double task_seconds) {
  const std::size_t t = std::max<std::size_t>(threads, 1);
  const std::size_t lo = tasks_for_min_work(task_seconds);
  const std::uint64_t share = remaining / (4 * std::max(threads_total, t));
  return static_cast<std::size_t>(std::clamp<std::uint64_t>(share, lo * t, 4 * lo * t));
}

std::size_t queue_low_water(std::size_t threads, double task_seconds) {
  return std::max<std::size_t>(threads, 1) * tasks_for_min_work(task_seconds);
}

std::size_t backlog_share(std::size_t backlog, std::size_t worker_threads, std::size_t local_threads) {
  const std::size_t w = std::max<std::size_t>(worker_threads, 1);
  return backlog * w / (w + std::max<std::size_t>(local_threads, 1));
}

double update_task_seconds(double mean, double seconds) {
  if (!(mean > 0)) return seconds;
  return mean + (seconds - mean) / 8.0;
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

RunSummary run_tasks(const MpiSession& session, const ShardPlan& plan, std::uint64_t tasks_before, const TaskFunction& task,
                     const CommitSink& sink, const DispatchOptions& options, DynamicDispatch /*policy*/) {
  RunSummary summary;
  const double cpu0 = process_cpu_seconds();
  double idle = 0;
  if (session.is_master()) {
    TOPOMORPH_CHECK(static_cast<bool>(sink), "rank 0 needs a commit sink");
    MpiMaster master(session, plan, tasks_before, task, sink, options);
    summary = master.run();
    idle = master.idle_seconds_;
  } else {
    idle = MpiWorker(task, options).run();
  }
  summary.cpu_seconds = session.gather(process_cpu_seconds() - cpu0);
  summary.idle_seconds = session.gather(idle);
  summary.peak_rss_mb = session.gather(peak_rss_mb());
  return summary;
}

}  // namespace topomorph::scheduler
