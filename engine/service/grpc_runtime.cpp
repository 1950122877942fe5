// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: process-wide settings of the gRPC runtime.
#include "engine/service/grpc_runtime.h"

#include <absl/synchronization/mutex.h>

#include <mutex>

namespace topomorph::engine {

void tune_grpc_runtime() {
  static std::once_flag once;
  std::call_once(once, [] { absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore); });
}

}  // namespace topomorph::engine
