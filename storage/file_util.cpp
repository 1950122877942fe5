// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: whole-file reads and exact numbers.
#include "storage/file_util.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/common/errors.h"

namespace topomorph::storage {

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw MissingInput(path.string() + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MissingInput(path.string() + ": cannot open (" + std::strerror(errno) + ")");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read failed");
  return buffer.str();
}

std::string exact_number(double value) {
  char buf[64];
  // std::to_chars without a precision gives the shortest text that round-trips exactly.
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, result.ptr);
}

}  // namespace topomorph::storage
