// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: immutable batch files of encoded task records.
#include "storage/batch_file.h"

#include <algorithm>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/hdf5_file.h"
#include "storage/result_schema.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
using detail::H5File;

void write_batch_file(const fs::path& path, const BatchHeader& header, std::vector<TaskRecord> records) {
  std::sort(records.begin(), records.end(), [](const TaskRecord& a, const TaskRecord& b) { return a.task < b.task; });
  std::vector<std::uint64_t> tasks, offsets{0};
  std::vector<double> seconds;
  std::string bytes;
  for (const TaskRecord& r : records) {
    tasks.push_back(r.task);
    bytes += r.bytes;
    offsets.push_back(bytes.size());
    seconds.push_back(r.seconds);
  }
  const fs::path tmp = temporary_path(path);
  try {
    H5File f = H5File::create(tmp);
    f.attr_string("/", schema::kAttrFormat, schema::kBatchFormatName);
    f.attr_u64("/", schema::kAttrVersion, schema::kVersion);
    f.attr_string("/", schema::kAttrRunKind, header.run_kind);
    f.attr_string("/", schema::kAttrRunFingerprint, header.fingerprint);
    f.attr_u64("/", schema::kAttrBatchSeq, header.seq);
    f.write_array(schema::kBatchTasks, H5T_NATIVE_UINT64, tasks.data(), tasks.size(), sizeof(std::uint64_t));
    f.write_array(schema::kBatchRecordOffsets, H5T_NATIVE_UINT64, offsets.data(), offsets.size(), sizeof(std::uint64_t));
    f.write_array(schema::kBatchRecords, H5T_NATIVE_UINT8, bytes.data(), bytes.size(), 1);
    f.write_array(schema::kBatchSeconds, H5T_NATIVE_DOUBLE, seconds.data(), seconds.size(), sizeof(double));
    f.close();
  } catch (const Error& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw IoError(std::string("cannot write batch file: ") + e.what());
  }
  publish_file(tmp, path);
}

namespace {

BatchHeader read_header(const H5File& f) {
  if (!f.has_attr("/", schema::kAttrFormat) || f.read_attr_string("/", schema::kAttrFormat) != schema::kBatchFormatName)
    throw StoreError(f.path().string() + ": not a topomorph batch file");
  const std::uint64_t version = f.read_attr_u64("/", schema::kAttrVersion);
  if (version != static_cast<std::uint64_t>(schema::kVersion))
    throw StoreError(f.path().string() + ": batch of schema version " + std::to_string(version) + ", this topomorph reads " +
                     std::to_string(schema::kVersion));
  return {f.read_attr_string("/", schema::kAttrRunKind), f.read_attr_string("/", schema::kAttrRunFingerprint),
          f.read_attr_u64("/", schema::kAttrBatchSeq)};
}

void check_tasks(const fs::path& path, const std::vector<std::uint64_t>& tasks) {
  for (std::size_t i = 1; i < tasks.size(); ++i)
    if (tasks[i] <= tasks[i - 1]) throw StoreError(path.string() + ": task ids not ascending at row " + std::to_string(i));
}

}  // namespace

BatchContents read_batch_file(const fs::path& path) {
  const H5File f = H5File::open_read(path);
  BatchContents b;
  b.header = read_header(f);
  b.tasks = f.read_vector<std::uint64_t>(schema::kBatchTasks, H5T_NATIVE_UINT64);
  b.offsets = f.read_vector<std::uint64_t>(schema::kBatchRecordOffsets, H5T_NATIVE_UINT64);
  const auto dims = f.dims(schema::kBatchRecords);
  b.bytes.assign(dims.empty() ? 0 : static_cast<std::size_t>(dims[0]), '\0');
  f.read_array(schema::kBatchRecords, H5T_NATIVE_UINT8, b.bytes.data(), b.bytes.size(), 1);
  b.seconds = f.read_vector<double>(schema::kBatchSeconds, H5T_NATIVE_DOUBLE);
  check_tasks(path, b.tasks);
  if (b.offsets.size() != b.tasks.size() + 1 || b.seconds.size() != b.tasks.size() || b.offsets.front() != 0 ||
      b.offsets.back() != b.bytes.size())
    throw StoreError(path.string() + ": record index does not match its records");
  for (std::size_t i = 1; i < b.offsets.size(); ++i)
    if (b.offsets[i] < b.offsets[i - 1])
      throw StoreError(path.string() + ": record offsets decrease at row " + std::to_string(i));
  return b;
}

std::vector<std::uint64_t> read_batch_tasks(const fs::path& path) {
  const H5File f = H5File::open_read(path);
  (void)read_header(f);
  auto tasks = f.read_vector<std::uint64_t>(schema::kBatchTasks, H5T_NATIVE_UINT64);
  check_tasks(path, tasks);
  return tasks;
}

}  // namespace topomorph::storage
