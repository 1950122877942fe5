// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what the dispatcher moves between ranks — a finished task as plain bytes. The record
// is the run kind's own encoding (opaque here); a failure is an outcome with its message, so an
// exception never crosses an MPI message.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace topomorph::scheduler {

struct TaskOutcome {
  std::uint64_t task = 0;
  bool ok = false;
  std::string error;   ///< why it failed (for the run summary; the record keeps it too)
  std::string record;  ///< encoded record for the store (also for failed tasks)
  double seconds = 0;  ///< wall time of the task
};

/// Runs one task: called concurrently on oneTBB threads, reads only shared inputs, never throws.
using TaskFunction = std::function<TaskOutcome(std::uint64_t task)>;
/// Receives finished tasks on rank 0's writer thread (commit_writer.h: one call at a time, in
/// submission order), in batches, and makes them durable; a throw stops the run (rank 0 reports it,
/// committed batches stay).
using CommitSink = std::function<void(std::vector<TaskOutcome>&& batch)>;

/// Little-endian, length-prefixed bytes of a list of outcomes (the layout of core/common/byte_codec.h),
/// after `prefix` (a message header), in one allocation of the exact size: a worker's message of a
/// few paths' in-between graphs is megabytes, and growing it (or prepending the header) would
/// hold it twice.
[[nodiscard]] std::string encode_outcomes(const std::vector<TaskOutcome>& outcomes, std::string_view prefix = {});
/// Inverse of encode_outcomes. \throw FormatError when the bytes are truncated or malformed
[[nodiscard]] std::vector<TaskOutcome> decode_outcomes(std::string_view bytes);

}  // namespace topomorph::scheduler
