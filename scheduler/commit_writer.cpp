// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: rank 0's writer thread.
#include "scheduler/commit_writer.h"

#include <sys/resource.h>

#include <chrono>

#include "core/common/errors.h"

namespace topomorph::scheduler {
namespace {

double thread_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace

CommitWriter::CommitWriter(const CommitSink& sink) : sink_(sink), thread_([this] { loop(); }) {}

CommitWriter::~CommitWriter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  work_cv_.notify_all();
  thread_.join();
}

void CommitWriter::rethrow_locked() {
  if (error_) std::rethrow_exception(error_);
}

void CommitWriter::submit(std::vector<TaskOutcome>&& batch) {
  TOPOMORPH_CHECK(!batch.empty(), "an empty batch");
  {
    std::lock_guard lock(mutex_);
    rethrow_locked();
    queued_ += batch.size();
    queue_.push_back(std::move(batch));
  }
  work_cv_.notify_one();
}

void CommitWriter::drain() {
  std::unique_lock lock(mutex_);
  done_cv_.wait(lock, [this] { return error_ || (queue_.empty() && !busy_); });
  rethrow_locked();
}

void CommitWriter::check() {
  std::lock_guard lock(mutex_);
  rethrow_locked();
}

std::uint64_t CommitWriter::committed_tasks() {
  std::lock_guard lock(mutex_);
  return committed_;
}

std::uint64_t CommitWriter::queued_tasks() {
  std::lock_guard lock(mutex_);
  return queued_;
}

double CommitWriter::sink_seconds() {
  std::lock_guard lock(mutex_);
  return seconds_;
}

double CommitWriter::sink_cpu_seconds() {
  std::lock_guard lock(mutex_);
  return cpu_seconds_;
}

void CommitWriter::loop() {
  while (true) {
    std::vector<TaskOutcome> batch;
    {
      std::unique_lock lock(mutex_);
      work_cv_.wait(lock, [this] { return stop_ || (!queue_.empty() && !error_); });
      if (stop_ || error_) return;
      batch = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    const std::size_t count = batch.size();
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_seconds();
    std::exception_ptr error;
    try {
      sink_(std::move(batch));
    } catch (...) {
      error = std::current_exception();
    }
    const double cpu = thread_cpu_seconds() - cpu0;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
      std::lock_guard lock(mutex_);
      busy_ = false;
      seconds_ += wall;
      cpu_seconds_ += cpu;
      queued_ -= count;
      if (error)
        error_ = error;
      else
        committed_ += count;
    }
    done_cv_.notify_all();
  }
}

}  // namespace topomorph::scheduler
