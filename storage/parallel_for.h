// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: how storage is handed a thread pool without owning one — the caller's parallel loop
// (the engine passes its oneTBB executor), so the store's writers stay free of threading libraries.
#pragma once

#include <cstddef>
#include <functional>

namespace topomorph::storage {

/// Calls `body(i)` once for every i in [0, count), possibly concurrently, and returns when every
/// call has returned. An empty ParallelFor means: run the loop on the calling thread.
using ParallelFor = std::function<void(std::size_t count, const std::function<void(std::size_t i)>& body)>;

/// Runs `body` over [0, count) with `parallel`, or in order on this thread when it is empty.
inline void run_parallel(const ParallelFor& parallel, std::size_t count, const std::function<void(std::size_t)>& body) {
  if (parallel && count > 1) {
    parallel(count, body);
    return;
  }
  for (std::size_t i = 0; i < count; ++i) body(i);
}

}  // namespace topomorph::storage
