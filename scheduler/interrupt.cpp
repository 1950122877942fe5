// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: clean stop on SIGINT / SIGTERM / SIGUSR1.
#include "scheduler/interrupt.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace topomorph::scheduler {
namespace {

volatile std::sig_atomic_t g_signal = 0;
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  if (g_signal != 0 && sig == SIGINT) {
    // Second Ctrl-C: the user wants out now; committed batches are safe on disk regardless.
    constexpr char kText[] = "\ninterrupted twice: aborting without waiting for the batch in flight\n";
    (void)!::write(STDERR_FILENO, kText, sizeof kText - 1);
    ::_exit(130);
  }
  g_signal = sig;
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR and the loops look at the flag
  for (int sig : {SIGINT, SIGTERM, SIGUSR1}) sigaction(sig, &sa, nullptr);
}

bool interrupt_requested() { return g_signal != 0; }
int interrupt_signal() { return static_cast<int>(g_signal); }
void reset_interrupt() { g_signal = 0; }

}  // namespace topomorph::scheduler
