// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the RAII layer over the HDF5 C API.
#include "storage/hdf5_file.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <limits>

#include "core/common/errors.h"
#include "storage/result_schema.h"

namespace topomorph::storage::detail {
namespace {

// HDF5 prints its own error stack to stderr by default; topomorph reports errors itself.
void silence_hdf5() {
  static const bool done = [] {
    // No library teardown at process exit: after a failed write (disk full) HDF5 1.10 keeps the
    // file it could not close and its exit handler then crashes in H5F__close_cb (a SIGSEGV after
    // the run had already reported the error; issue 14's disk-full test). Every file is closed
    // explicitly (H5File::close) before it is renamed into place, so there is nothing left for
    // that handler to do. Must precede any other HDF5 call to take effect.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

H5Id plist(hid_t cls) { return H5Id(H5Pcreate(cls), H5Pclose); }

// Object creation properties shared by every group and dataset: no access/modification times,
// so two runs writing the same content produce the same bytes.
void no_times(hid_t pl) { H5Pset_obj_track_times(pl, 0); }

}  // namespace

H5Id fixed_string_type(std::size_t length) {
  H5Id t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), std::max<std::size_t>(length, 1));
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  return t;
}

void H5File::fail(const std::string& what) const {
  // HDF5's own messages are silenced; the operating system's reason for a failed write is the one
  // a user can act on ("No space left on device"), so it is named when it is one of those.
  const int err = errno;
  const bool os = err == ENOSPC || err == EDQUOT || err == EIO || err == EROFS || err == EFBIG;
  throw StoreError(path_.string() + ": " + what + (os ? std::string(" (") + std::strerror(err) + ")" : std::string()));
}

H5File H5File::create(const std::filesystem::path& path) {
  silence_hdf5();
  H5Id fcpl = plist(H5P_FILE_CREATE);
  no_times(fcpl.get());
  H5Id fapl = plist(H5P_FILE_ACCESS);
  // Earliest format: readable by every HDF5 ≥ 1.8 tool (h5dump, h5py) and stable in bytes.
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_EARLIEST, H5F_LIBVER_V18);
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  if (id < 0) throw CannotCreate(path.string() + ": cannot create HDF5 file (" + std::strerror(errno) + ")");
  return H5File(H5Id(id, H5Fclose), path);
}

H5File H5File::open_read(const std::filesystem::path& path) {
  silence_hdf5();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MissingInput(path.string() + ": does not exist");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw StoreError(path.string() + ": not an HDF5 file (truncated or foreign)");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw StoreError(path.string() + ": cannot open HDF5 file");
  return H5File(H5Id(id, H5Fclose), path);
}

void H5File::close() {
  if (file_.get() < 0) return;
  if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0) fail("flush failed");
  const hid_t id = file_.release();  // close explicitly to see the result
  if (H5Fclose(id) < 0) fail("close failed");
}

void H5File::create_group(const std::string& name) {
  H5Id gcpl = plist(H5P_GROUP_CREATE);
  no_times(gcpl.get());
  H5Id g(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
  if (g.get() < 0) fail("cannot create group " + name);
}

namespace {
H5Id open_object(hid_t file, const std::string& object) { return H5Id(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose); }
}  // namespace

void H5File::attr_string(const std::string& object, const std::string& name, const std::string& value) {
  H5Id obj = open_object(id(), object);
  H5Id type = fixed_string_type(value.size());
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Id attr(H5Acreate2(obj.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  std::string buf = value;
  if (buf.empty()) buf.push_back('\0');
  if (attr.get() < 0 || H5Awrite(attr.get(), type.get(), buf.data()) < 0) fail("cannot write attribute " + object + "@" + name);
}

void H5File::attr_u64(const std::string& object, const std::string& name, std::uint64_t value) {
  H5Id obj = open_object(id(), object);
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Id attr(H5Acreate2(obj.get(), name.c_str(), H5T_STD_U64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.get() < 0 || H5Awrite(attr.get(), H5T_NATIVE_UINT64, &value) < 0)
    fail("cannot write attribute " + object + "@" + name);
}

void H5File::attr_f64(const std::string& object, const std::string& name, double value) {
  H5Id obj = open_object(id(), object);
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Id attr(H5Acreate2(obj.get(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.get() < 0 || H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0)
    fail("cannot write attribute " + object + "@" + name);
}

void H5File::write_array(const std::string& name, hid_t type, const void* data, std::size_t count, std::size_t element_size) {
  H5Id ds = create_array(name, type, count, element_size);
  if (count > 0 && H5Dwrite(ds.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) fail("cannot write dataset " + name);
}

void H5File::write_raw_array(const std::string& name, hid_t type, const void* data, std::size_t count) {
  H5Id ds = create_raw_array(name, type, count);
  if (count > 0 && H5Dwrite(ds.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) fail("cannot write dataset " + name);
}

H5Id H5File::create_raw_array(const std::string& name, hid_t type, std::size_t count) {
  const hsize_t dims[1] = {count};
  H5Id space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  H5Id dcpl = plist(H5P_DATASET_CREATE);
  no_times(dcpl.get());
  H5Pset_layout(dcpl.get(), H5D_CONTIGUOUS);
  H5Id ds(H5Dcreate2(id(), name.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) fail("cannot create dataset " + name);
  return ds;
}

void H5File::write_raw_pieces(const std::string& name, const std::vector<std::string_view>& pieces) {
  std::size_t count = 0;
  for (std::string_view p : pieces) count += p.size();
  H5Id ds = create_raw_array(name, H5T_NATIVE_UINT8, count);
  std::size_t at = 0;
  for (std::string_view p : pieces) {
    if (p.empty()) continue;
    const hsize_t start[1] = {at}, n[1] = {p.size()};
    write_block(ds.get(), name, H5T_NATIVE_UINT8, 1, start, n, p.data());
    at += p.size();
  }
}

H5Id H5File::create_array(const std::string& name, hid_t type, std::size_t count, std::size_t element_size,
                          std::size_t chunk_rows) {
  const hsize_t dims[1] = {count};
  H5Id space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  H5Id dcpl = plist(H5P_DATASET_CREATE);
  no_times(dcpl.get());
  if (count > 0) {
    // Chunk rows sized so one chunk is at most ~kTableChunkRows elements; shuffle helps deflate
    // on the packed integer and double columns.
    const hsize_t chunk[1] = {std::min<hsize_t>(count, chunk_rows == 0 ? schema::kTableChunkRows : chunk_rows)};
    H5Pset_chunk(dcpl.get(), 1, chunk);
    if (element_size > 1) H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), schema::kDeflateLevel);
  }
  H5Id ds(H5Dcreate2(id(), name.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) fail("cannot create dataset " + name);
  return ds;
}

RowWriter::RowWriter(H5File& file, const std::string& name, hid_t type, std::size_t total, std::size_t element_size,
                     std::size_t chunk_rows)
    : file_(file),
      name_(name),
      dataset_(file.create_array(name, type, total, element_size, chunk_rows)),
      type_(type),
      total_(total),
      element_size_(element_size),
      chunk_rows_(chunk_rows == 0 ? schema::kTableChunkRows : chunk_rows) {
  buffer_.reserve(chunk_rows_ * element_size_);
}

void RowWriter::push(const void* row) {
  const char* bytes = static_cast<const char*>(row);
  buffer_.insert(buffer_.end(), bytes, bytes + element_size_);
  if (buffer_.size() == chunk_rows_ * element_size_) flush();
}

void RowWriter::push_rows(const void* rows, std::size_t count) {
  const char* bytes = static_cast<const char*>(rows);
  const std::size_t chunk_bytes = chunk_rows_ * element_size_;
  std::size_t left = count * element_size_;
  while (left > 0) {
    const std::size_t take = std::min(left, chunk_bytes - buffer_.size());
    buffer_.insert(buffer_.end(), bytes, bytes + take);
    bytes += take;
    left -= take;
    if (buffer_.size() == chunk_bytes) flush();
  }
}

void H5File::write_block(hid_t dataset, const std::string& name, hid_t type, int rank, const hsize_t* start, const hsize_t* count,
                         const void* data) {
  H5Id fspace(H5Dget_space(dataset), H5Sclose);
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  H5Id mspace(H5Screate_simple(rank, count, nullptr), H5Sclose);
  if (H5Dwrite(dataset, type, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0) fail("cannot write dataset " + name);
}

void RowWriter::flush() {
  const std::size_t rows = chunks_ ? counted_ : buffer_.size() / element_size_;
  if (rows == 0) return;
  if (written_ + rows > total_) file_.fail(name_ + ": more rows than planned");
  if (direct_) {
    QueuedChunk chunk;
    if (chunks_) {
      const std::size_t k = chunks_written_ + queued_.size();
      chunk.deflated_bytes = chunks_(k, k == 0 ? &buffer_ : nullptr);
      chunk.deflated = true;
      if (k == 0 && buffer_.size() < rows) file_.fail(name_ + ": the first deflated chunk came without its raw rows");
      counted_ = 0;
    }
    if (cache_chunks_ > 0 && written_ == 0) {
      // The first write of a dataset creates its chunk index (H5D__alloc_storage), and where the
      // index lies depends on when that happens, so the first chunk goes in as before: through the
      // cache, where it stays until H5Dwrite_chunk replaces it (evicting it unwritten).
      const hsize_t start[1] = {0}, n[1] = {rows};
      file_.write_block(dataset_.get(), name_, type_, 1, start, n, buffer_.data());
    }
    // HDF5 would evict the oldest cached chunk to make room for this one: write it now.
    if (cache_chunks_ > 0 && queued_.size() >= cache_chunks_) write_oldest();
    if (!chunks_) chunk.raw = std::move(buffer_);
    queued_.push_back(std::move(chunk));
    buffer_ = std::vector<char>();
    if (!chunks_) buffer_.reserve(chunk_rows_ * element_size_);
    if (cache_chunks_ == 0) write_oldest();
    written_ += rows;
    return;
  }
  const hsize_t start[1] = {written_}, n[1] = {rows};
  file_.write_block(dataset_.get(), name_, type_, 1, start, n, buffer_.data());
  written_ += rows;
  buffer_.clear();
}

void RowWriter::deflate_with(ParallelFor parallel) {
  TOPOMORPH_CHECK(element_size_ == 1, name_ + ": direct chunk writes are for byte datasets (no shuffle filter)");
  TOPOMORPH_CHECK(written_ == 0 && buffer_.empty(), name_ + ": deflate_with after rows were pushed");
  if (total_ == 0) return;  // no chunks (create_array stores an empty dataset unfiltered)
  // How many chunks the dataset's chunk cache holds (HDF5's default: 1 MiB, 521 slots).
  H5Id dapl(H5Dget_access_plist(dataset_.get()), H5Pclose);
  std::size_t slots = 0, bytes = 0;
  double w0 = 0;
  if (dapl.get() < 0 || H5Pget_chunk_cache(dapl.get(), &slots, &bytes, &w0) < 0)
    file_.fail("cannot read the chunk cache of dataset " + name_);
  const std::size_t chunk_bytes = std::min(chunk_rows_, total_) * element_size_;
  cache_chunks_ = chunk_bytes > bytes ? 0 : std::min(bytes / chunk_bytes, slots);
  parallel_ = std::move(parallel);
  direct_ = true;
}

bool deflate_chunk_like_hdf5(std::vector<char>& raw, std::size_t chunk_bytes, std::vector<unsigned char>& deflated) {
  raw.resize(chunk_bytes, '\0');  // HDF5 fills the rest of a partial chunk with the fill value, 0
  uLongf size = compressBound(static_cast<uLong>(chunk_bytes));
  deflated.resize(size);
  const int z = compress2(deflated.data(), &size, reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(chunk_bytes),
                          static_cast<int>(schema::kDeflateLevel));
  deflated.resize(size);
  return z == Z_OK;
}

void RowWriter::deflated_from(DeflatedChunks chunks) {
  TOPOMORPH_CHECK(direct_ || total_ == 0, name_ + ": deflated_from needs deflate_with first");
  TOPOMORPH_CHECK(written_ == 0 && buffer_.empty() && counted_ == 0, name_ + ": deflated_from after rows were pushed");
  chunks_ = std::move(chunks);
}

void RowWriter::push_counted(std::size_t count) {
  TOPOMORPH_CHECK(static_cast<bool>(chunks_), name_ + ": push_counted needs deflated_from first");
  while (count > 0) {
    const std::size_t take = std::min(count, chunk_rows_ - counted_);
    counted_ += take;
    count -= take;
    if (counted_ == chunk_rows_) flush();
  }
}

void RowWriter::write_oldest() {
  TOPOMORPH_CHECK(!queued_.empty(), name_ + ": no chunk to write");
  if (!queued_.front().deflated) {
    // Every queued chunk not deflated yet, together: they are the next ones written.
    std::vector<QueuedChunk*> undeflated;
    for (QueuedChunk& c : queued_)
      if (!c.deflated) undeflated.push_back(&c);
    const std::size_t chunk_bytes = std::min(chunk_rows_, total_) * element_size_;
    std::vector<char> ok(undeflated.size(), 1);
    run_parallel(parallel_, undeflated.size(), [&](std::size_t i) {
      QueuedChunk& c = *undeflated[i];
      ok[i] = deflate_chunk_like_hdf5(c.raw, chunk_bytes, c.deflated_bytes) ? 1 : 0;
      std::vector<char>().swap(c.raw);
      c.deflated = true;
    });
    for (char z : ok)
      if (z == 0) file_.fail(name_ + ": deflate failed (zlib)");
  }
  const QueuedChunk& c = queued_.front();
  const hsize_t offset[1] = {static_cast<hsize_t>(chunks_written_ * std::min(chunk_rows_, total_))};
  if (H5Dwrite_chunk(dataset_.get(), H5P_DEFAULT, 0, offset, c.deflated_bytes.size(), c.deflated_bytes.data()) < 0)
    file_.fail("cannot write a chunk of dataset " + name_);
  ++chunks_written_;
  queued_.pop_front();
}

void RowWriter::finish() {
  flush();
  // Closing the dataset flushes HDF5's chunk cache oldest first.
  while (!queued_.empty()) write_oldest();
  if (written_ != total_) file_.fail(name_ + ": " + std::to_string(written_) + " rows written of " + std::to_string(total_));
  dataset_.reset();
}

void H5File::write_strings(const std::string& name, const std::vector<std::string>& values) {
  std::size_t length = 1;
  for (const auto& v : values) length = std::max(length, v.size());
  std::vector<char> buf(values.size() * length, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) std::memcpy(buf.data() + i * length, values[i].data(), values[i].size());
  H5Id type = fixed_string_type(length);
  write_array(name, type.get(), buf.data(), values.size(), 1);
}

H5Id H5File::create_matrix(const std::string& name, std::size_t rows, std::size_t cols) {
  const hsize_t dims[2] = {rows, cols};
  H5Id space(H5Screate_simple(2, dims, nullptr), H5Sclose);
  H5Id dcpl = plist(H5P_DATASET_CREATE);
  no_times(dcpl.get());
  if (rows > 0 && cols > 0) {
    const hsize_t chunk[2] = {std::min<hsize_t>(rows, schema::kMatrixChunk), std::min<hsize_t>(cols, schema::kMatrixChunk)};
    H5Pset_chunk(dcpl.get(), 2, chunk);
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), schema::kDeflateLevel);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    H5Pset_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, &nan);
  }
  H5Id ds(H5Dcreate2(id(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) fail("cannot create dataset " + name);
  return ds;
}

void H5File::write_matrix(const std::string& name, const double* data, std::size_t rows, std::size_t cols) {
  H5Id ds = create_matrix(name, rows, cols);
  if (rows > 0 && cols > 0 && H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail("cannot write dataset " + name);
}

MatrixRowWriter::MatrixRowWriter(H5File& file, const std::string& name, std::size_t rows, std::size_t cols)
    : file_(file),
      name_(name),
      dataset_(file.create_matrix(name, rows, cols)),
      rows_(rows),
      cols_(cols),
      band_rows_(schema::kMatrixChunk) {
  buffer_.reserve(band_rows_ * cols_);
}

void MatrixRowWriter::push(const double* row) {
  buffer_.insert(buffer_.end(), row, row + cols_);
  if (buffer_.size() == band_rows_ * cols_) flush();
}

void MatrixRowWriter::flush() {
  const std::size_t rows = cols_ == 0 ? 0 : buffer_.size() / cols_;
  if (rows == 0) return;
  if (written_ + rows > rows_) file_.fail(name_ + ": more rows than planned");
  const hsize_t start[2] = {written_, 0}, n[2] = {rows, cols_};
  file_.write_block(dataset_.get(), name_, H5T_NATIVE_DOUBLE, 2, start, n, buffer_.data());
  written_ += rows;
  buffer_.clear();
}

void MatrixRowWriter::finish() {
  flush();
  if (cols_ > 0 && written_ != rows_)
    file_.fail(name_ + ": " + std::to_string(written_) + " rows written of " + std::to_string(rows_));
  dataset_.reset();
}

bool H5File::exists(const std::string& name) const {
  // Walk the path so that a missing intermediate group is "absent", not an error.
  std::string partial;
  std::size_t pos = 1;
  while (pos <= name.size()) {
    const std::size_t next = name.find('/', pos);
    partial = name.substr(0, next == std::string::npos ? name.size() : next);
    if (H5Lexists(id(), partial.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return true;
}

bool H5File::has_attr(const std::string& object, const std::string& name) const {
  return H5Aexists_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string H5File::read_attr_string(const std::string& object, const std::string& name) const {
  H5Id attr(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.get() < 0) fail("missing attribute " + object + "@" + name);
  H5Id ftype(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(ftype.get()) != H5T_STRING || H5Tis_variable_str(ftype.get()) > 0)
    fail("attribute " + object + "@" + name + " is not a fixed string");
  const std::size_t size = H5Tget_size(ftype.get());
  H5Id mtype = fixed_string_type(size);
  std::string buf(size, '\0');
  if (H5Aread(attr.get(), mtype.get(), buf.data()) < 0) fail("cannot read attribute " + object + "@" + name);
  buf.resize(std::strlen(buf.c_str()));
  return buf;
}

std::uint64_t H5File::read_attr_u64(const std::string& object, const std::string& name) const {
  H5Id attr(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  std::uint64_t v = 0;
  if (attr.get() < 0 || H5Aread(attr.get(), H5T_NATIVE_UINT64, &v) < 0) fail("missing attribute " + object + "@" + name);
  return v;
}

double H5File::read_attr_f64(const std::string& object, const std::string& name) const {
  H5Id attr(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  double v = 0;
  if (attr.get() < 0 || H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0) fail("missing attribute " + object + "@" + name);
  return v;
}

std::vector<hsize_t> H5File::dims(const std::string& name) const {
  H5Id ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) fail("missing dataset " + name);
  H5Id space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("bad dataspace of " + name);
  std::vector<hsize_t> d(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
  return d;
}

void H5File::read_array(const std::string& name, hid_t type, void* data, std::size_t count, std::size_t /*element_size*/) const {
  H5Id ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) fail("missing dataset " + name);
  if (count == 0) return;
  if (H5Dread(ds.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) fail("cannot read dataset " + name + " (corrupt?)");
}

void H5File::read_rows(const std::string& name, hid_t type, void* data, std::size_t first, std::size_t count) const {
  H5Id ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) fail("missing dataset " + name);
  if (count == 0) return;
  H5Id fspace(H5Dget_space(ds.get()), H5Sclose);
  const hsize_t start[1] = {first}, n[1] = {count};
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, n, nullptr);
  H5Id mspace(H5Screate_simple(1, n, nullptr), H5Sclose);
  if (H5Dread(ds.get(), type, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0) fail("cannot read rows of " + name);
}

std::vector<std::string> H5File::read_strings(const std::string& name) const {
  H5Id ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) fail("missing dataset " + name);
  H5Id ftype(H5Dget_type(ds.get()), H5Tclose);
  const std::size_t length = H5Tget_size(ftype.get());
  const auto d = dims(name);
  const std::size_t n = d.empty() ? 0 : static_cast<std::size_t>(d[0]);
  std::vector<char> buf(n * length + 1, '\0');
  H5Id mtype = fixed_string_type(length);
  if (n > 0 && H5Dread(ds.get(), mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) fail("cannot read " + name);
  std::vector<std::string> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* s = buf.data() + i * length;
    out[i].assign(s, strnlen(s, length));
  }
  return out;
}

H5Dataset H5File::open_dataset(const std::string& name, std::size_t cache_bytes) const {
  H5Id dapl = plist(H5P_DATASET_ACCESS);
  // 521 hash slots (a prime, as the HDF5 guide advises) for up to cache_bytes of decoded chunks.
  H5Pset_chunk_cache(dapl.get(), 521, cache_bytes, 1.0);
  H5Id ds(H5Dopen2(id(), name.c_str(), dapl.get()), H5Dclose);
  if (ds.get() < 0) fail("missing dataset " + name);
  return H5Dataset(std::move(ds), path_.string() + ": " + name);
}

void H5Dataset::fail(const std::string& what) const { throw StoreError(where_ + ": " + what); }

std::vector<hsize_t> H5Dataset::dims() const {
  H5Id space(H5Dget_space(dataset_.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("bad dataspace");
  std::vector<hsize_t> d(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
  return d;
}

void H5Dataset::read_rows(hid_t type, void* data, std::size_t first, std::size_t count) const {
  if (count == 0) return;
  H5Id fspace(H5Dget_space(dataset_.get()), H5Sclose);
  const hsize_t start[1] = {first}, n[1] = {count};
  if (H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, n, nullptr) < 0) fail("rows out of range");
  H5Id mspace(H5Screate_simple(1, n, nullptr), H5Sclose);
  if (H5Dread(dataset_.get(), type, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0) fail("cannot read rows");
}

void H5Dataset::read_matrix_rows(double* data, std::size_t first, std::size_t count) const {
  const auto d = dims();
  if (d.size() != 2) fail("not a matrix");
  if (count == 0) return;
  H5Id fspace(H5Dget_space(dataset_.get()), H5Sclose);
  const hsize_t start[2] = {first, 0}, n[2] = {count, d[1]};
  if (H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, n, nullptr) < 0) fail("rows out of range");
  H5Id mspace(H5Screate_simple(2, n, nullptr), H5Sclose);
  if (H5Dread(dataset_.get(), H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0) fail("cannot read rows");
}

H5Id pair_row_type() {
  using schema::PairRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(PairRow)), H5Tclose);
  H5Tinsert(t.get(), "source", offsetof(PairRow, source), H5T_NATIVE_UINT32);
  H5Tinsert(t.get(), "target", offsetof(PairRow, target), H5T_NATIVE_UINT32);
  H5Tinsert(t.get(), "status", offsetof(PairRow, status), H5T_NATIVE_UINT8);
  H5Tinsert(t.get(), "reversed", offsetof(PairRow, reversed), H5T_NATIVE_UINT8);
  H5Tinsert(t.get(), "target_turns", offsetof(PairRow, target_turns), H5T_NATIVE_UINT8);
  H5Tinsert(t.get(), "energy", offsetof(PairRow, energy), H5T_NATIVE_DOUBLE);
  H5Tinsert(t.get(), "energy_forward", offsetof(PairRow, energy_forward), H5T_NATIVE_DOUBLE);
  H5Tinsert(t.get(), "energy_backward", offsetof(PairRow, energy_backward), H5T_NATIVE_DOUBLE);
  H5Tinsert(t.get(), "deformation", offsetof(PairRow, deformation), H5T_NATIVE_DOUBLE);
  H5Tinsert(t.get(), "connectivity", offsetof(PairRow, connectivity), H5T_NATIVE_DOUBLE);
  H5Tinsert(t.get(), "split", offsetof(PairRow, split), H5T_NATIVE_DOUBLE);
  H5Tinsert(t.get(), "part_pair_begin", offsetof(PairRow, part_pair_begin), H5T_NATIVE_UINT64);
  H5Tinsert(t.get(), "part_pair_count", offsetof(PairRow, part_pair_count), H5T_NATIVE_UINT32);
  H5Tinsert(t.get(), "unmatched_begin", offsetof(PairRow, unmatched_begin), H5T_NATIVE_UINT64);
  H5Tinsert(t.get(), "unmatched_count", offsetof(PairRow, unmatched_count), H5T_NATIVE_UINT32);
  return t;
}

H5Id part_pair_row_type() {
  using schema::PartPairRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(PartPairRow)), H5Tclose);
  H5Tinsert(t.get(), "match", offsetof(PartPairRow, match), H5T_NATIVE_UINT32);
  H5Tinsert(t.get(), "source_part", offsetof(PartPairRow, source_part), H5T_NATIVE_UINT32);
  H5Tinsert(t.get(), "target_part", offsetof(PartPairRow, target_part), H5T_NATIVE_UINT32);
  H5Tinsert(t.get(), "kind", offsetof(PartPairRow, kind), H5T_NATIVE_UINT8);
  H5Tinsert(t.get(), "origin", offsetof(PartPairRow, origin), H5T_NATIVE_UINT8);
  H5Tinsert(t.get(), "split", offsetof(PartPairRow, split), H5T_NATIVE_UINT8);
  H5Tinsert(t.get(), "piece", offsetof(PartPairRow, piece), H5T_NATIVE_UINT16);
  return t;
}

H5Id unmatched_row_type() {
  using schema::UnmatchedRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(UnmatchedRow)), H5Tclose);
  H5Tinsert(t.get(), "side", offsetof(UnmatchedRow, side), H5T_NATIVE_UINT8);
  H5Tinsert(t.get(), "part", offsetof(UnmatchedRow, part), H5T_NATIVE_UINT32);
  return t;
}

H5Id error_row_type() {
  using schema::ErrorRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(ErrorRow)), H5Tclose);
  H5Tinsert(t.get(), "pair_row", offsetof(ErrorRow, pair_row), H5T_NATIVE_UINT64);
  H5Id s = fixed_string_type(schema::kErrorLength);
  H5Tinsert(t.get(), "message", offsetof(ErrorRow, message), s.get());
  return t;
}

}  // namespace topomorph::storage::detail
