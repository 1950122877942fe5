// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a thin RAII layer over the HDF5 C API for the result store (internal to storage).
// Every write is deterministic: object time tracking is off, strings are fixed-length and
// null-padded, compound rows are packed, so equal content gives equal bytes.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "storage/parallel_for.h"

namespace topomorph::storage::detail {

/// Owns one hid_t and closes it with the matching H5*close.
class H5Id {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Id() = default;
  H5Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~H5Id() { reset(); }
  H5Id(H5Id&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = H5I_INVALID_HID; }
  H5Id& operator=(H5Id&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = other.id_;
      closer_ = other.closer_;
      other.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  [[nodiscard]] hid_t get() const { return id_; }
  /// Gives up ownership without closing.
  hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }
  void reset() {
    if (id_ >= 0 && closer_ != nullptr) closer_(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

class H5File;

/// An open dataset for repeated reads (a server's hot path): its chunk cache survives between
/// reads, so neighbouring rows cost no second decompression. Not thread-safe; callers serialise.
class H5Dataset {
 public:
  H5Dataset() = default;  ///< no dataset; open one with H5File::open_dataset
  [[nodiscard]] std::vector<hsize_t> dims() const;
  /// Rows [first, first + count) of a 1-D dataset, converted to memory type `type`.
  void read_rows(hid_t type, void* data, std::size_t first, std::size_t count) const;
  /// Rows [first, first + count) × every column of a 2-D float64 dataset, row-major.
  void read_matrix_rows(double* data, std::size_t first, std::size_t count) const;

 private:
  friend class H5File;
  H5Dataset(H5Id dataset, std::string where) : dataset_(std::move(dataset)), where_(std::move(where)) {}
  [[noreturn]] void fail(const std::string& what) const;
  H5Id dataset_;
  std::string where_;  ///< "file: /dataset" for messages
};

/// An HDF5 file being written or read; errors are StoreError/IoError naming the file and object.
class H5File {
 public:
  /// Creates (truncating) a file for writing. \throw CannotCreate
  static H5File create(const std::filesystem::path& path);
  /// Opens a file read-only. \throw MissingInput when absent, StoreError when not HDF5
  static H5File open_read(const std::filesystem::path& path);

  /// Closes the file (flushing everything); later calls are errors. \throw IoError
  void close();
  [[nodiscard]] hid_t id() const { return file_.get(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  // -- writing ---------------------------------------------------------------------------------
  void create_group(const std::string& name);
  void attr_string(const std::string& object, const std::string& name, const std::string& value);
  void attr_u64(const std::string& object, const std::string& name, std::uint64_t value);
  void attr_f64(const std::string& object, const std::string& name, double value);
  /// 1-D dataset of `count` elements of memory/file type `type` (chunked, compressed when count > 0).
  void write_array(const std::string& name, hid_t type, const void* data, std::size_t count, std::size_t element_size);
  /// 1-D dataset of `count` elements stored contiguous and unfiltered: for bulk bytes that are
  /// written once and read back by row ranges soon after (a batch's records), where compression
  /// costs more CPU than the disk it saves.
  void write_raw_array(const std::string& name, hid_t type, const void* data, std::size_t count);
  /// write_raw_array of uint8 elements given as pieces stored back to back (each piece is written
  /// where it lies, without gathering the pieces into one buffer first).
  void write_raw_pieces(const std::string& name, const std::vector<std::string_view>& pieces);
  /// Fixed-length, null-padded strings (length of the longest, at least 1).
  void write_strings(const std::string& name, const std::vector<std::string>& values);
  /// rows × cols doubles, chunked and compressed.
  void write_matrix(const std::string& name, const double* data, std::size_t rows, std::size_t cols);

  // -- reading ---------------------------------------------------------------------------------
  [[nodiscard]] bool exists(const std::string& name) const;
  [[nodiscard]] bool has_attr(const std::string& object, const std::string& name) const;
  [[nodiscard]] std::string read_attr_string(const std::string& object, const std::string& name) const;
  [[nodiscard]] std::uint64_t read_attr_u64(const std::string& object, const std::string& name) const;
  [[nodiscard]] double read_attr_f64(const std::string& object, const std::string& name) const;
  /// Number of elements of a 1-D dataset (or rows × cols of a 2-D one).
  [[nodiscard]] std::vector<hsize_t> dims(const std::string& name) const;
  /// Reads a whole dataset into `data` (count elements of `element_size`, converted to `type`).
  void read_array(const std::string& name, hid_t type, void* data, std::size_t count, std::size_t element_size) const;
  /// Reads rows [first, first + count) of a 1-D dataset.
  void read_rows(const std::string& name, hid_t type, void* data, std::size_t first, std::size_t count) const;
  [[nodiscard]] std::vector<std::string> read_strings(const std::string& name) const;
  /// Opens a dataset for repeated reads with a chunk cache of `cache_bytes`. \throw StoreError when absent
  [[nodiscard]] H5Dataset open_dataset(const std::string& name, std::size_t cache_bytes = std::size_t{16} << 20) const;

  template <typename T>
  [[nodiscard]] std::vector<T> read_vector(const std::string& name, hid_t type) const {
    const auto d = dims(name);
    std::size_t n = 1;
    for (hsize_t x : d) n *= static_cast<std::size_t>(x);
    std::vector<T> out(n);
    read_array(name, type, out.data(), n, sizeof(T));
    return out;
  }

 private:
  H5File(H5Id file, std::filesystem::path path) : file_(std::move(file)), path_(std::move(path)) {}
  friend class RowWriter;
  friend class MatrixRowWriter;
  [[noreturn]] void fail(const std::string& what) const;
  /// Writes the block of `rank` dimensions at `start` of size `count` of dataset `name` (open as
  /// `dataset`) from `data` (memory type `type`, row-major): RowWriter's and MatrixRowWriter's band.
  void write_block(hid_t dataset, const std::string& name, hid_t type, int rank, const hsize_t* start, const hsize_t* count,
                   const void* data);
  /// Creates a 1-D contiguous, unfiltered dataset of `count` elements (write_raw_array's layout).
  H5Id create_raw_array(const std::string& name, hid_t type, std::size_t count);
  /// Creates a rows × cols float64 dataset with write_matrix's chunking and filters.
  H5Id create_matrix(const std::string& name, std::size_t rows, std::size_t cols);
  /// Creates a 1-D dataset of `count` elements with the store's chunking and filters.
  H5Id create_array(const std::string& name, hid_t type, std::size_t count, std::size_t element_size, std::size_t chunk_rows = 0);
  H5Id file_;
  std::filesystem::path path_;
};

/// One chunk of a byte dataset as HDF5's deflate filter makes it: `raw` zero-padded to
/// `chunk_bytes` (HDF5 fills the rest of a partial chunk with the fill value, 0), then zlib
/// compress2 at the store's level. \return false when zlib fails (`deflated` is then unspecified)
[[nodiscard]] bool deflate_chunk_like_hdf5(std::vector<char>& raw, std::size_t chunk_bytes, std::vector<unsigned char>& deflated);

/// A 1-D dataset of known final length written front to back, one whole chunk at a time (so each
/// compressed chunk is written once and the bytes do not depend on how rows arrive).
class RowWriter {
 public:
  /// `chunk_rows`: rows per compressed chunk (0 = the store's kTableChunkRows).
  RowWriter(H5File& file, const std::string& name, hid_t type, std::size_t total, std::size_t element_size,
            std::size_t chunk_rows = 0);
  RowWriter(const RowWriter&) = delete;
  RowWriter& operator=(const RowWriter&) = delete;
  void push(const void* row);
  /// Appends `count` rows stored back to back.
  void push_rows(const void* rows, std::size_t count);
  /// Writes the last partial chunk. \throw StoreError when fewer or more rows than `total` arrived
  void finish();

  /// From here on, chunks are deflated by `parallel` (a few at a time) and written to the file as
  /// they are (H5Dwrite_chunk), each at the moment HDF5's chunk cache of the dataset would have
  /// written it (when a new chunk needs its room, and oldest first at the end), and each as HDF5's
  /// deflate filter would have made it (zlib compress2 at the store's level; the last chunk
  /// zero-padded as HDF5 pads it): the file has the same bytes as with plain writes, whatever
  /// `parallel` is (the first chunk is also written through the cache, as before, because the
  /// dataset's chunk index is created at its first write). Memory: the chunks the cache holds
  /// (1 MiB by default), raw and deflated. Tested against plain writes in hdf5_row_writer_test.
  /// \pre element_size 1 (wider elements are shuffled first), nothing pushed yet
  void deflate_with(ParallelFor parallel);

  /// Chunk `k` of the dataset, deflated as deflate_with deflates it (deflate_chunk_like_hdf5), and
  /// for k = 0 also its raw bytes in `*raw` (the first chunk goes through the cache); asked once
  /// per chunk, in order.
  using DeflatedChunks = std::function<std::vector<unsigned char>(std::size_t k, std::vector<char>* raw)>;
  /// From here on, the rows' bytes are not pushed: push_counted(n) counts n rows, and each chunk's
  /// bytes come from `chunks` (deflated earlier, e.g. on a pass before the dataset exists), written
  /// at the moments deflate_with writes them — the file gets the same bytes as from push_rows.
  /// \pre deflate_with was called (or the dataset is empty), nothing pushed yet
  void deflated_from(DeflatedChunks chunks);
  /// Counts `count` rows whose bytes deflated_from's chunks hold.
  void push_counted(std::size_t count);

 private:
  struct QueuedChunk {
    std::vector<char> raw;
    std::vector<unsigned char> deflated_bytes;
    bool deflated = false;
  };
  void flush();
  /// Writes the oldest queued chunk, deflating it (and every queued chunk after it) first.
  void write_oldest();
  H5File& file_;
  std::string name_;
  H5Id dataset_;
  hid_t type_;
  std::size_t total_, element_size_, chunk_rows_, written_ = 0;
  std::vector<char> buffer_;
  bool direct_ = false;           ///< deflate_with was called
  ParallelFor parallel_;          ///< deflate_with's
  std::size_t cache_chunks_ = 0;  ///< chunks the dataset's chunk cache holds
  std::size_t chunks_written_ = 0;
  std::deque<QueuedChunk> queued_;  ///< chunks HDF5 would still hold in its cache, oldest first
  DeflatedChunks chunks_;           ///< deflated_from's
  std::size_t counted_ = 0;         ///< rows counted by push_counted in the chunk being filled
};

/// A rows × cols float64 dataset (write_matrix's layout) of known row count written front to back,
/// one band of chunk rows at a time (so each compressed chunk is written once).
class MatrixRowWriter {
 public:
  MatrixRowWriter(H5File& file, const std::string& name, std::size_t rows, std::size_t cols);
  MatrixRowWriter(const MatrixRowWriter&) = delete;
  MatrixRowWriter& operator=(const MatrixRowWriter&) = delete;
  /// Appends one row of `cols` values.
  void push(const double* row);
  /// Writes the last partial band. \throw StoreError when fewer or more rows than `rows` arrived
  void finish();

 private:
  void flush();
  H5File& file_;
  std::string name_;
  H5Id dataset_;
  std::size_t rows_, cols_, band_rows_, written_ = 0;
  std::vector<double> buffer_;
};

/// A fixed-length, null-padded string type of `length` bytes (at least 1).
[[nodiscard]] H5Id fixed_string_type(std::size_t length);

/// Compound types of the schema rows (memory layout == file layout, packed).
[[nodiscard]] H5Id pair_row_type();
[[nodiscard]] H5Id part_pair_row_type();
[[nodiscard]] H5Id unmatched_row_type();
[[nodiscard]] H5Id error_row_type();

}  // namespace topomorph::storage::detail
