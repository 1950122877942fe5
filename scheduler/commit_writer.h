// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: rank 0's writer thread — the commit sink of a run (the store's single writer) runs on
// its own thread, batch after batch in submission order, so rank 0's main thread keeps answering
// workers and feeding its pool while a batch is written and made durable (issue 11: with the sink
// on the main thread, the pool ran dry during every commit).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "scheduler/task_outcome.h"

namespace topomorph::scheduler {

class CommitWriter {
 public:
  /// Starts the writer thread; `sink` must outlive the writer.
  explicit CommitWriter(const CommitSink& sink);
  /// Finishes the batch being written and stops; batches still queued are not committed (a run
  /// that unwinds through here leaves them to --resume).
  ~CommitWriter();
  CommitWriter(const CommitWriter&) = delete;
  CommitWriter& operator=(const CommitWriter&) = delete;

  /// Queues `batch` (non-empty) for the sink. \throw the sink's first error, if it failed before
  void submit(std::vector<TaskOutcome>&& batch);
  /// Waits until every submitted batch has returned from the sink. \throw the sink's first error
  void drain();
  /// Rethrows the sink's first error, if any (call once per dispatch loop so a failed commit stops
  /// the run promptly).
  void check();

  /// Tasks whose batch has returned from the sink (durable).
  [[nodiscard]] std::uint64_t committed_tasks();
  /// Tasks submitted and not yet durable.
  [[nodiscard]] std::uint64_t queued_tasks();
  /// Wall and CPU seconds of the writer thread inside the sink (CPU: getrusage RUSAGE_THREAD).
  [[nodiscard]] double sink_seconds();
  [[nodiscard]] double sink_cpu_seconds();

 private:
  void loop();
  void rethrow_locked();
  const CommitSink& sink_;
  std::mutex mutex_;
  std::condition_variable work_cv_, done_cv_;
  std::deque<std::vector<TaskOutcome>> queue_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::uint64_t committed_ = 0, queued_ = 0;
  double seconds_ = 0, cpu_seconds_ = 0;
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace topomorph::scheduler
