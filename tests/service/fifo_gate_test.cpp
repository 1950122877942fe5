// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of engine/service/fifo_gate.h: at most N holders, waiters admitted oldest first, and a
// waiter whose deadline passes leaves the queue.
#include "engine/service/fifo_gate.h"

#include <gtest/gtest.h>

#include <mutex>
#include <thread>
#include <vector>

namespace topomorph {
namespace {

using engine::FifoGate;
using Clock = std::chrono::system_clock;

/// Waits (bounded) until `gate` has `count` waiters.
bool await_waiters(const FifoGate& gate, std::size_t count) {
  for (int k = 0; k < 5000; ++k) {
    if (gate.waiting() == count) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

TEST(FifoGate, AdmitsAtMostItsSlotsAndTheOldestWaiterFirst) {
  FifoGate gate(2);
  const auto no_deadline = Clock::time_point::max();
  ASSERT_TRUE(gate.enter(no_deadline));
  ASSERT_TRUE(gate.enter(no_deadline));
  std::mutex mutex;
  std::vector<int> order;
  std::vector<std::thread> waiters;
  for (int id = 0; id < 4; ++id) {
    waiters.emplace_back([&, id] {
      const FifoGate::Pass pass(gate, no_deadline);
      ASSERT_TRUE(pass.admitted());
      std::lock_guard lock(mutex);
      order.push_back(id);
    });
    // Each joins the queue before the next starts, so arrival order is 0, 1, 2, 3.
    ASSERT_TRUE(await_waiters(gate, static_cast<std::size_t>(id) + 1));
  }
  {
    std::lock_guard lock(mutex);
    EXPECT_TRUE(order.empty()) << "a third holder got in while both slots were held";
  }
  gate.leave();  // one slot: the waiters pass it on, oldest first
  for (auto& t : waiters) t.join();
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(gate.waiting(), 0u);
  gate.leave();
  // Both slots free again: two enter at once, a third cannot before its deadline.
  EXPECT_TRUE(gate.enter(Clock::now()));
  EXPECT_TRUE(gate.enter(Clock::now()));
  EXPECT_FALSE(gate.enter(Clock::now() + std::chrono::milliseconds(20)));
}

TEST(FifoGate, AWaiterWhoseDeadlinePassesGivesUpItsPlace) {
  FifoGate gate(1);
  ASSERT_TRUE(gate.enter(Clock::time_point::max()));
  bool late = true;
  bool patient = false;
  std::thread impatient([&] { late = gate.enter(Clock::now() + std::chrono::milliseconds(30)); });
  ASSERT_TRUE(await_waiters(gate, 1));
  std::thread waiting([&] {
    patient = gate.enter(Clock::time_point::max());
    if (patient) gate.leave();
  });
  impatient.join();
  EXPECT_FALSE(late);
  ASSERT_TRUE(await_waiters(gate, 1));  // only the patient one is left in the queue
  gate.leave();                         // and it gets the slot, not the one that gave up
  waiting.join();
  EXPECT_TRUE(patient);
  EXPECT_EQ(gate.waiting(), 0u);
  EXPECT_TRUE(gate.enter(Clock::now()));
}

TEST(FifoGate, RefusesZeroSlots) { EXPECT_ANY_THROW(FifoGate(0)); }

}  // namespace
}  // namespace topomorph
