// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: an immutable batch file of any run kind — the encoded records of a few tasks, written
// under a temporary name and published complete (README "Result store"; layout in result_schema.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace topomorph::storage {

/// One finished task as a run stores it: its 64-bit id, the run kind's encoded record, wall time.
struct TaskRecord {
  std::uint64_t task = 0;
  std::string bytes;     ///< the kind's codec (e.g. encode_pair_record)
  double seconds = 0.0;  ///< wall time of the task (timing only; never part of a comparison)
  bool operator==(const TaskRecord&) const = default;
};

/// What identifies the run a batch belongs to (written as root attributes, checked on reading).
struct BatchHeader {
  std::string run_kind;     ///< schema::kRunAllPairs, ...
  std::string fingerprint;  ///< the run's identity, 16 hex digits
  std::uint64_t seq = 0;    ///< batch sequence number in its run
};

/// Writes `records` (sorted by task id first) as the batch file `path`, published complete
/// (durable_file.h). \throw CannotCreate / IoError naming the file; nothing is left under `path`
void write_batch_file(const std::filesystem::path& path, const BatchHeader& header, std::vector<TaskRecord> records);

/// A batch file read back; record i is bytes [offsets[i], offsets[i+1]).
struct BatchContents {
  BatchHeader header;
  std::vector<std::uint64_t> tasks;
  std::vector<std::uint64_t> offsets;
  std::string bytes;
  std::vector<double> seconds;
  [[nodiscard]] std::size_t size() const { return tasks.size(); }
  [[nodiscard]] std::string_view record(std::size_t i) const {
    return std::string_view(bytes).substr(offsets[i], offsets[i + 1] - offsets[i]);
  }
};

/// Reads a whole batch file and checks its structure (offsets monotone and within the bytes, tasks
/// ascending, one seconds value per task). \throw MissingInput; StoreError naming the file
[[nodiscard]] BatchContents read_batch_file(const std::filesystem::path& path);

/// The task ids of a batch file only (what a resume needs). \throw MissingInput; StoreError
[[nodiscard]] std::vector<std::uint64_t> read_batch_tasks(const std::filesystem::path& path);

/// A batch file open for reading its records one at a time (consolidation): the index (tasks,
/// offsets, seconds; checked as read_batch_file does) is in memory, each record's bytes are read
/// when asked for, so a reader costs 24 bytes per record plus the record being read.
class BatchReader {
 public:
  /// \throw MissingInput; StoreError naming the file
  [[nodiscard]] static BatchReader open(const std::filesystem::path& path);
  BatchReader(BatchReader&&) noexcept;
  BatchReader& operator=(BatchReader&&) noexcept;
  ~BatchReader();
  [[nodiscard]] const BatchHeader& header() const;
  [[nodiscard]] const std::vector<std::uint64_t>& tasks() const;
  [[nodiscard]] std::size_t size() const { return tasks().size(); }
  [[nodiscard]] double seconds(std::size_t i) const;
  /// The bytes of record i (i < size()). \throw StoreError when the file cannot be read
  [[nodiscard]] std::string record(std::size_t i) const;

 private:
  struct Impl;
  explicit BatchReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace topomorph::storage
