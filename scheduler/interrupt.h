// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: SIGINT / SIGTERM / SIGUSR1 (Slurm's warning signal) ask a run to stop cleanly: the
// batch in flight is finished and committed, then the run exits 75 (rerun with --resume).
// A second SIGINT aborts at once.
#pragma once

namespace topomorph::scheduler {

/// Installs the handlers (idempotent). Thread-safety: call from the main thread.
void install_interrupt_handlers();
/// True once a stop was requested (async-signal-safe flag).
[[nodiscard]] bool interrupt_requested();
/// The signal that asked for the stop (0 when none).
[[nodiscard]] int interrupt_signal();
/// For tests: forget a previous request.
void reset_interrupt();

}  // namespace topomorph::scheduler
