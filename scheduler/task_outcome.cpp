// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the bytes of task outcomes inside MPI messages.
#include "scheduler/task_outcome.h"

#include "core/common/byte_codec.h"

namespace topomorph::scheduler {

namespace {
template <typename T>
void put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);  // as ByteWriter::put
}
void put_bytes(std::string& out, std::string_view bytes) {
  put<std::uint64_t>(out, bytes.size());
  out.append(bytes);
}
}  // namespace

std::string encode_outcomes(const std::vector<TaskOutcome>& outcomes, std::string_view prefix) {
  std::size_t size = prefix.size() + sizeof(std::uint64_t);
  for (const TaskOutcome& o : outcomes) size += 8 + 1 + 8 + 8 + o.error.size() + 8 + o.record.size();
  std::string out;
  out.reserve(size);
  out.append(prefix);
  put<std::uint64_t>(out, outcomes.size());
  for (const TaskOutcome& o : outcomes) {
    put(out, o.task);
    put<std::uint8_t>(out, o.ok ? 1 : 0);
    put(out, o.seconds);
    put_bytes(out, o.error);
    put_bytes(out, o.record);
  }
  return out;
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
