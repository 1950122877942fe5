// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a first-come first-served limit on how many calls compute at once (LiveInBetween).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <list>
#include <mutex>

namespace topomorph::engine {

/// At most `slots` holders at a time; callers beyond that wait and are let in in arrival order.
///
/// gRPC's synchronous server runs every call on a thread of its own, so 32 concurrent
/// LiveInBetween calls on a 2-core host were 32 threads sharing 2 cores: the scheduler let some run
/// through and starved others (p50 13 ms, p99 107 ms at 32 clients). Admitting as many as there
/// are cores, oldest first, is meant to give every call about the same wait; on the shared host
/// (load 7-11) it halved p99 in one measurement and not in another, and fewer runnable threads
/// also got a smaller share of the cores, so `serve --live-slots N` turns it on, it is not default.
class FifoGate {
 public:
  /// \pre slots >= 1
  explicit FifoGate(std::size_t slots);
  FifoGate(const FifoGate&) = delete;
  FifoGate& operator=(const FifoGate&) = delete;

  /// Waits for a slot (arrival order) until `deadline`. True = admitted (call leave() once); false =
  /// the deadline passed first, and the caller's place was given up.
  [[nodiscard]] bool enter(std::chrono::system_clock::time_point deadline);
  /// Frees a slot, handing it to the oldest waiter. \pre a successful enter() not yet left
  void leave();
  /// Callers waiting now.
  [[nodiscard]] std::size_t waiting() const;

  /// Holds a slot for a scope.
  class Pass {
   public:
    Pass(FifoGate& gate, std::chrono::system_clock::time_point deadline) : gate_(gate), admitted_(gate.enter(deadline)) {}
    ~Pass() {
      if (admitted_) gate_.leave();
    }
    Pass(const Pass&) = delete;
    Pass& operator=(const Pass&) = delete;
    [[nodiscard]] bool admitted() const { return admitted_; }

   private:
    FifoGate& gate_;
    bool admitted_;
  };

 private:
  struct Waiter {
    std::condition_variable wake;
    bool admitted = false;
  };
  mutable std::mutex mutex_;
  std::size_t free_;
  std::list<Waiter*> queue_;  ///< oldest first
};

}  // namespace topomorph::engine
