// SPDX-License-Identifier: GPL-3.0-or-later
// RowWriter's direct chunk writes (deflate_with, and deflated_from for chunks deflated beforehand):
// the same file bytes as HDF5's own filter path, whatever runs the deflate, for datasets of many
// chunks, of one short chunk and of chunks too big for the chunk cache.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/common/errors.h"
#include "core/common/rng.h"
#include "storage/hdf5_file.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

namespace fs = std::filesystem;
using storage::detail::H5File;
using storage::detail::RowWriter;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Text that deflates to different sizes chunk by chunk (words drawn from a seeded generator).
std::string text_of(std::size_t bytes, std::uint64_t seed) {
  static const char* const words[] = {"{\"parts\":[", "0.125,", "-3.5e-2,", "\"leg_", "]},", "1.0", "\"contact\"", " "};
  Rng rng(seed);
  std::string out;
  while (out.size() < bytes) out += words[rng.uniform_int(0, static_cast<int>(std::size(words)) - 1)];
  out.resize(bytes);
  return out;
}

/// Runs every index on its own thread (a real concurrent ParallelFor).
void on_threads(std::size_t count, const std::function<void(std::size_t)>& body) {
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < count; ++i) threads.emplace_back([&body, i] { body(i); });
  for (auto& t : threads) t.join();
}

/// A file with a byte dataset of `total` bytes in chunks of `chunk` bytes, written in pieces of
/// `piece` bytes, interleaved with a uint32 column (so the chunks of both compete for file space in
/// the order their caches write them); `direct` writes the bytes with deflate_with(parallel).
void write_file(const fs::path& path, const std::string& text, std::size_t chunk, std::size_t piece, bool direct,
                const storage::ParallelFor& parallel) {
  H5File f = H5File::create(path);
  const std::size_t pieces = (text.size() + piece - 1) / piece;
  RowWriter counter(f, "/counter", H5T_NATIVE_UINT32, pieces, 4, 64);
  RowWriter bytes(f, "/bytes", H5T_NATIVE_UINT8, text.size(), 1, chunk);
  if (direct) bytes.deflate_with(parallel);
  for (std::size_t i = 0; i < pieces; ++i) {
    const auto n = static_cast<std::uint32_t>(i);
    counter.push(&n);
    const std::size_t first = i * piece;
    bytes.push_rows(text.data() + first, std::min(piece, text.size() - first));
  }
  counter.finish();
  bytes.finish();
  f.close();
}

TEST(RowWriter, DirectDeflatedChunksGiveTheBytesOfHdf5sOwnFilter) {
  const testing::TempDir tmp;
  struct Case {
    std::size_t total, chunk, piece;
  };
  // 21 chunks of 64 KiB (the cache holds 16: evictions from the 17th on, then 16 at the end), a
  // partial last chunk; one dataset shorter than its chunk; chunks of 2 MiB (larger than the 1 MiB
  // cache: written at once); chunks of 256 KiB as blends.h5's graph texts.
  for (const Case c : {Case{21 * 65536 + 977, 65536, 5000}, Case{3000, 65536, 700},
                       Case{5 * (std::size_t{2} << 20) + 1, std::size_t{2} << 20, 300000}, Case{9 * 262144 + 5, 262144, 17000}}) {
    const std::string text = text_of(c.total, c.total);
    const fs::path plain = tmp / "plain.h5", serial = tmp / "serial.h5", threads = tmp / "threads.h5";
    write_file(plain, text, c.chunk, c.piece, false, {});
    write_file(serial, text, c.chunk, c.piece, true, {});
    write_file(threads, text, c.chunk, c.piece, true, on_threads);
    const std::string expected = bytes_of(plain);
    for (const fs::path& p : {serial, threads}) {
      const std::string got = bytes_of(p);
      const auto [a, b] = std::mismatch(got.begin(), got.end(), expected.begin(), expected.end());
      EXPECT_TRUE(a == got.end() && b == expected.end())
          << p.filename() << ": " << c.total << " bytes in chunks of " << c.chunk << ": " << got.size() << " bytes against "
          << expected.size() << ", first difference at byte " << (a - got.begin());
    }
    // And the dataset reads back as written.
    const H5File f = H5File::open_read(threads);
    std::string back(c.total, '\0');
    f.read_array("/bytes", H5T_NATIVE_UINT8, back.data(), back.size(), 1);
    EXPECT_EQ(back, text);
  }
}

/// write_file's file with the bytes' chunks deflated before the dataset exists
/// (deflate_chunk_like_hdf5, as blends.h5's first pass does) and counted in (deflated_from).
void write_file_predeflated(const fs::path& path, const std::string& text, std::size_t chunk, std::size_t piece) {
  const std::size_t chunk_bytes = std::min(chunk, text.size());
  std::vector<std::vector<unsigned char>> deflated;
  std::vector<char> first;
  for (std::size_t at = 0; at < text.size(); at += chunk_bytes) {
    std::vector<char> raw(text.begin() + static_cast<std::ptrdiff_t>(at),
                          text.begin() + static_cast<std::ptrdiff_t>(std::min(at + chunk_bytes, text.size())));
    if (at == 0) first = raw;
    deflated.emplace_back();
    ASSERT_TRUE(storage::detail::deflate_chunk_like_hdf5(raw, chunk_bytes, deflated.back()));
  }
  H5File f = H5File::create(path);
  const std::size_t pieces = (text.size() + piece - 1) / piece;
  RowWriter counter(f, "/counter", H5T_NATIVE_UINT32, pieces, 4, 64);
  RowWriter bytes(f, "/bytes", H5T_NATIVE_UINT8, text.size(), 1, chunk);
  bytes.deflate_with({});
  std::size_t asked = 0;
  bytes.deflated_from([&](std::size_t k, std::vector<char>* raw) {
    EXPECT_EQ(k, asked++);  // once per chunk, in order
    EXPECT_EQ(raw != nullptr, k == 0);
    if (raw != nullptr) *raw = first;
    return deflated.at(k);
  });
  for (std::size_t i = 0; i < pieces; ++i) {
    const auto n = static_cast<std::uint32_t>(i);
    counter.push(&n);
    bytes.push_counted(std::min(piece, text.size() - i * piece));
  }
  counter.finish();
  bytes.finish();
  f.close();
  EXPECT_EQ(asked, deflated.size());
}

TEST(RowWriter, ChunksDeflatedBeforehandGiveTheBytesOfHdf5sOwnFilter) {
  const testing::TempDir tmp;
  struct Case {
    std::size_t total, chunk, piece;
  };
  // As above: evictions and a partial last chunk, one short chunk, chunks larger than the cache,
  // blends.h5's 256 KiB graph chunks, and pieces larger than a chunk.
  for (const Case c : {Case{21 * 65536 + 977, 65536, 5000}, Case{3000, 65536, 700},
                       Case{5 * (std::size_t{2} << 20) + 1, std::size_t{2} << 20, 300000}, Case{9 * 262144 + 5, 262144, 17000},
                       Case{6 * 65536, 65536, 200000}}) {
    const std::string text = text_of(c.total, c.total + 1);
    const fs::path plain = tmp / "plain.h5", counted = tmp / "counted.h5";
    write_file(plain, text, c.chunk, c.piece, false, {});
    write_file_predeflated(counted, text, c.chunk, c.piece);
    EXPECT_EQ(bytes_of(counted), bytes_of(plain)) << c.total << " bytes in chunks of " << c.chunk;
    const H5File f = H5File::open_read(counted);
    std::string back(c.total, '\0');
    f.read_array("/bytes", H5T_NATIVE_UINT8, back.data(), back.size(), 1);
    EXPECT_EQ(back, text);
  }
}

TEST(RowWriter, DirectChunkWritesRefuseWideElementsAndLateCalls) {
  const testing::TempDir tmp;
  H5File f = H5File::create(tmp / "x.h5");
  RowWriter wide(f, "/wide", H5T_NATIVE_UINT32, 10, 4);
  EXPECT_THROW(wide.deflate_with({}), InvalidInput);
  RowWriter late(f, "/late", H5T_NATIVE_UINT8, 10, 1);
  const char c = 'a';
  late.push(&c);
  EXPECT_THROW(late.deflate_with({}), InvalidInput);
  EXPECT_THROW(late.deflated_from({}), InvalidInput);  // before deflate_with
  RowWriter uncounted(f, "/uncounted", H5T_NATIVE_UINT8, 10, 1);
  EXPECT_THROW(uncounted.push_counted(3), InvalidInput);  // before deflated_from
}

}  // namespace
}  // namespace topomorph
