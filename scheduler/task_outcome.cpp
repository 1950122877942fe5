// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the bytes of task outcomes inside MPI messages.
#include "scheduler/task_outcome.h"

#include "core/common/byte_codec.h"

namespace topomorph::scheduler {

std::string encode_outcomes(const std::vector<TaskOutcome>& outcomes) {
  ByteWriter w;
  w.put<std::uint64_t>(outcomes.size());
  for (const TaskOutcome& o : outcomes) {
    w.put(o.task);
    w.put<std::uint8_t>(o.ok ? 1 : 0);
    w.put(o.seconds);
    w.put_bytes(o.error);
    w.put_bytes(o.record);
  }
  return w.take();
}

std::vector<TaskOutcome> decode_outcomes(std::string_view bytes) {
  ByteReader rd(bytes, "task outcome message");
  // Each outcome takes at least 8 + 1 + 8 + 8 + 8 bytes.
  const std::uint64_t n = rd.get_count(33);
  std::vector<TaskOutcome> out(n);
  for (TaskOutcome& o : out) {
    o.task = rd.get<std::uint64_t>();
    o.ok = rd.get<std::uint8_t>() != 0;
    o.seconds = rd.get<double>();
    o.error = rd.get_bytes();
    o.record = rd.get_bytes();
  }
  rd.expect_done();
  return out;
}

}  // namespace topomorph::scheduler
