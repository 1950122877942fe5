// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: where the authors' real chair pair lives (read in place, never copied).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>

namespace topomorph::testing {

/// ../shared/data, or $TOPOMORPH_SHARED_DATA; nullopt when the folder is absent.
[[nodiscard]] std::optional<std::filesystem::path> shared_data_dir();

/// The CB1_CB2 pair folder, or nullopt when absent.
[[nodiscard]] std::optional<std::filesystem::path> chair_pair_dir();

/// Path of the topomorph binary and of the source tree, fixed at build time.
[[nodiscard]] std::filesystem::path topomorph_binary();
[[nodiscard]] std::filesystem::path source_dir();

}  // namespace topomorph::testing

/// Skips the current test, saying why, when the shared chair pair is not present.
#define TOPOMORPH_REQUIRE_CHAIR_PAIR(dir_var)                                                    \
  const auto dir_var##_opt = ::topomorph::testing::chair_pair_dir();                             \
  if (!dir_var##_opt)                                                                            \
    GTEST_SKIP() << "the authors' chair pair (../shared/data/topoblend-CB1_CB2) is absent; set " \
                    "TOPOMORPH_SHARED_DATA to the folder holding it";                            \
  const std::filesystem::path dir_var = *dir_var##_opt
