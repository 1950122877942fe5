// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: process-wide settings of the gRPC runtime that `serve`, `query` and `bench serve` share.
#pragma once

namespace topomorph::engine {

/// Turns off Abseil's mutex deadlock detection for this process, once (idempotent, thread-safe).
///
/// Debian 12 builds Abseil without NDEBUG, so every absl::Mutex lock inside gRPC 1.51 records its
/// lock order in a global cycle graph (absl's debug default, `kAbort`): under a GetDistance load
/// that graph bookkeeping (GraphCycles::GetId / InsertEdge / RemoveNode and the global lock around
/// it) was ~5 % of the server's CPU and serialised its threads. It is a debugging aid for gRPC's
/// own lock order, not a safety check of ours; release builds of Abseil have it off.
/// Call before the first channel or server is made.
void tune_grpc_runtime();

}  // namespace topomorph::engine
