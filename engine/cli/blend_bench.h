// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blending benchmark (issue 10 "Plausibility" and "Speed") — what `topomorph bench
// blend` and tests/bench/blend_quality print. On a generated benchmark, each shape is blended with
// its GeoTopo-nearest shapes of its category; every path's in-betweens (rejected ones kept) are
// measured by core/blend/blend_quality.h per category, pooled and per path index; then the speed of
// filtered paths (b* in-betweens with their filters, the kept ones described) on pairs of 12-24
// parts, on 1 and 2 threads.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "core/blend/blend_quality.h"

namespace topomorph::engine {

struct BlendBenchOptions {
  std::size_t count = 15;       ///< shapes per category (generate_collection)
  std::uint64_t seed = 2026;    ///< generator seed (also the run seed of the paths)
  std::string category;         ///< only this category ("" = all)
  bool exact = false;           ///< generate exact (noise-free) shapes
  std::size_t nearest = 3;      ///< partners per shape
  std::size_t paths = 20;       ///< N paths per pair
  std::size_t inbetweens = 20;  ///< b*
  BlendQualityOptions quality{};
  bool measure_quality = true;
  bool measure_speed = true;
  std::size_t worst = 0;  ///< list the N worst paths (most detached + rejected in-betweens)
};

/// Runs the benchmark; returns the printed report and fills `json` with the same figures.
/// \throw InvalidInput for an unknown category
[[nodiscard]] std::string run_blend_bench(const BlendBenchOptions& options, nlohmann::json& json);

}  // namespace topomorph::engine
