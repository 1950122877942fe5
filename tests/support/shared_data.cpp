// SPDX-License-Identifier: GPL-3.0-or-later
#include "tests/support/shared_data.h"

#include <cstdlib>

namespace topomorph::testing {

std::optional<std::filesystem::path> shared_data_dir() {
  const char* env = std::getenv("TOPOMORPH_SHARED_DATA");
  const std::filesystem::path dir =
      env != nullptr && *env != '\0' ? std::filesystem::path(env) : std::filesystem::path(TOPOMORPH_DEFAULT_SHARED_DATA);
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

std::optional<std::filesystem::path> chair_pair_dir() {
  const auto dir = shared_data_dir();
  if (!dir) return std::nullopt;
  const auto pair = *dir / "topoblend-CB1_CB2";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(pair / "Source" / "SimpleChair1.xml", ec)) return std::nullopt;
  return pair;
}

std::filesystem::path topomorph_binary() { return TOPOMORPH_BINARY; }
std::filesystem::path source_dir() { return TOPOMORPH_SOURCE_DIR; }

}  // namespace topomorph::testing
