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
  std::vector<std::string_view> pieces;
  for (const TaskRecord& r : records) {
    tasks.push_back(r.task);
    pieces.push_back(r.bytes);
    offsets.push_back(offsets.back() + r.bytes.size());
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
    // The records are most of a batch's bytes (a blend path's in-between graphs: ~16 KB each) and
    // are read back once, by consolidation, right after: deflating them in 4 KiB chunks cost more
    // CPU than computing the paths (README "Blends at scale"), so they are stored contiguous.
    // Written record by record (no copy of the batch's bytes into one buffer first).
    f.write_raw_pieces(schema::kBatchRecords, pieces);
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

/// Reads and checks the index of a batch (everything but the record bytes); the records' length.
std::size_t read_index(const H5File& f, BatchHeader& header, std::vector<std::uint64_t>& tasks,
                       std::vector<std::uint64_t>& offsets, std::vector<double>& seconds) {
  const fs::path& path = f.path();
  header = read_header(f);
  tasks = f.read_vector<std::uint64_t>(schema::kBatchTasks, H5T_NATIVE_UINT64);
  offsets = f.read_vector<std::uint64_t>(schema::kBatchRecordOffsets, H5T_NATIVE_UINT64);
  const auto dims = f.dims(schema::kBatchRecords);
  const std::size_t bytes = dims.empty() ? 0 : static_cast<std::size_t>(dims[0]);
  seconds = f.read_vector<double>(schema::kBatchSeconds, H5T_NATIVE_DOUBLE);
  check_tasks(path, tasks);
  if (offsets.size() != tasks.size() + 1 || seconds.size() != tasks.size() || offsets.front() != 0 || offsets.back() != bytes)
    throw StoreError(path.string() + ": record index does not match its records");
  for (std::size_t i = 1; i < offsets.size(); ++i)
    if (offsets[i] < offsets[i - 1]) throw StoreError(path.string() + ": record offsets decrease at row " + std::to_string(i));
  return bytes;
}

}  // namespace

BatchContents read_batch_file(const fs::path& path) {
  const H5File f = H5File::open_read(path);
  BatchContents b;
  b.bytes.assign(read_index(f, b.header, b.tasks, b.offsets, b.seconds), '\0');
  f.read_array(schema::kBatchRecords, H5T_NATIVE_UINT8, b.bytes.data(), b.bytes.size(), 1);
  return b;
}

std::vector<std::uint64_t> read_batch_tasks(const fs::path& path) {
  const H5File f = H5File::open_read(path);
  (void)read_header(f);
  auto tasks = f.read_vector<std::uint64_t>(schema::kBatchTasks, H5T_NATIVE_UINT64);
  check_tasks(path, tasks);
  return tasks;
}

struct BatchReader::Impl {
  H5File file;
  detail::H5Dataset records;
  BatchHeader header;
  std::vector<std::uint64_t> tasks, offsets;
  std::vector<double> seconds;
};

BatchReader::BatchReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BatchReader::BatchReader(BatchReader&&) noexcept = default;
BatchReader& BatchReader::operator=(BatchReader&&) noexcept = default;
BatchReader::~BatchReader() = default;

BatchReader BatchReader::open(const fs::path& path) {
  H5File f = H5File::open_read(path);
  BatchHeader header;
  std::vector<std::uint64_t> tasks, offsets;
  std::vector<double> seconds;
  (void)read_index(f, header, tasks, offsets, seconds);
  // Batches written before the records were stored contiguous are chunked and deflated: a 1 MiB
  // chunk cache keeps one record's chunks decoded while it is read.
  detail::H5Dataset records = f.open_dataset(schema::kBatchRecords, std::size_t{1} << 20);
  return BatchReader(std::unique_ptr<Impl>(
      new Impl{std::move(f), std::move(records), std::move(header), std::move(tasks), std::move(offsets), std::move(seconds)}));
}

const BatchHeader& BatchReader::header() const { return impl_->header; }
const std::vector<std::uint64_t>& BatchReader::tasks() const { return impl_->tasks; }
double BatchReader::seconds(std::size_t i) const { return impl_->seconds.at(i); }

std::string BatchReader::record(std::size_t i) const {
  const std::uint64_t first = impl_->offsets.at(i), end = impl_->offsets.at(i + 1);
  std::string bytes(static_cast<std::size_t>(end - first), '\0');
  impl_->records.read_rows(H5T_NATIVE_UINT8, bytes.data(), static_cast<std::size_t>(first), bytes.size());
  return bytes;
}

}  // namespace topomorph::storage
