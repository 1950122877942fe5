// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: explicit little-endian byte encodings of plain values (records inside MPI messages and
// batch files). Every field is written on its own, so the bytes depend neither on struct padding
// nor on the compiler; a reader checks every length against the bytes left.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

#include "core/common/errors.h"

namespace topomorph {

static_assert(std::endian::native == std::endian::little, "topomorph encodes records little-endian");

/// Appends values to a byte string.
class ByteWriter {
 public:
  template <typename T>
  requires(std::is_arithmetic_v<T> || std::is_enum_v<T>) void put(T value) {
    out_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void put_bytes(std::string_view bytes) {
    put<std::uint64_t>(bytes.size());
    out_.append(bytes);
  }
  [[nodiscard]] std::size_t size() const { return out_.size(); }
  [[nodiscard]] std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

/// Reads values back; any read past the end throws, naming `what` (e.g. "pair record").
class ByteReader {
 public:
  ByteReader(std::string_view bytes, const char* what) : in_(bytes), what_(what) {}
  template <typename T>
  requires(std::is_arithmetic_v<T> || std::is_enum_v<T>) T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, in_.data() + pos_, sizeof value);
    pos_ += sizeof value;
    return value;
  }
  std::string get_bytes() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string out(in_.substr(pos_, n));
    pos_ += n;
    return out;
  }
  /// A count of items of at least `item_bytes` each, checked against the bytes left.
  std::uint64_t get_count(std::size_t item_bytes) {
    const auto n = get<std::uint64_t>();
    if (item_bytes > 0 && n > (in_.size() - pos_) / item_bytes)
      throw FormatError(std::string(what_) + ": count " + std::to_string(n) + " exceeds the bytes left");
    return n;
  }
  [[nodiscard]] bool done() const { return pos_ == in_.size(); }
  /// Throws unless every byte was read.
  void expect_done() const {
    if (!done()) throw FormatError(std::string(what_) + ": " + std::to_string(in_.size() - pos_) + " trailing bytes");
  }

 private:
  void need(std::uint64_t n) const {
    if (n > in_.size() - pos_) throw FormatError(std::string(what_) + ": truncated");
  }
  std::string_view in_;
  const char* what_;
  std::size_t pos_ = 0;
};

}  // namespace topomorph
