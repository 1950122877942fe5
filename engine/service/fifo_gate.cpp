// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a first-come first-served limit on how many calls compute at once.
#include "engine/service/fifo_gate.h"

#include "core/common/errors.h"

namespace topomorph::engine {

FifoGate::FifoGate(std::size_t slots) : free_(slots) { TOPOMORPH_CHECK(slots >= 1, "FifoGate: at least one slot"); }

bool FifoGate::enter(std::chrono::system_clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  if (queue_.empty() && free_ > 0) {
    --free_;
    return true;
  }
  Waiter self;
  const auto place = queue_.insert(queue_.end(), &self);
  while (!self.admitted) {
    if (deadline == std::chrono::system_clock::time_point::max()) {  // no deadline
      self.wake.wait(lock);
    } else if (self.wake.wait_until(lock, deadline) == std::cv_status::timeout && !self.admitted) {
      queue_.erase(place);
      return false;
    }
  }
  return true;  // leave() took `self` off the queue and passed its slot on
}

void FifoGate::leave() {
  std::lock_guard lock(mutex_);
  if (queue_.empty()) {
    ++free_;
    return;
  }
  Waiter* next = queue_.front();
  queue_.pop_front();
  next->admitted = true;
  next->wake.notify_one();
}

std::size_t FifoGate::waiting() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

}  // namespace topomorph::engine
