// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: reading a secret from a file.
#include "engine/service/secret_file.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "core/common/errors.h"
#include "storage/file_util.h"

namespace topomorph::engine {

std::string read_secret_file(const std::string& path, const char* flag) {
  const std::string text = storage::read_file(path);
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw InvalidInput(std::string(flag) + " " + path + ": the file is empty");
  const auto last = text.find_last_not_of(" \t\r\n");
  std::error_code ec;
  const auto mode = std::filesystem::status(path, ec).permissions();
  using std::filesystem::perms;
  if (!ec && (mode & (perms::group_read | perms::others_read)) != perms::none)
    spdlog::warn("{} {}: readable by group or others (chmod 600 it)", flag, path);
  return text.substr(first, last - first + 1);
}

}  // namespace topomorph::engine
