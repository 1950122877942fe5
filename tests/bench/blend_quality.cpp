// SPDX-License-Identifier: GPL-3.0-or-later
// Blending quality and speed on the procedural benchmark (issue 10 "Plausibility" and "Speed"): the
// same study as `topomorph bench blend` (engine/cli/blend_bench.h: each shape with its GeoTopo-nearest
// shapes of its category; blown up, non-finite, detached at --touch × ℓ and rejected by each filter,
// per category, pooled and per path; filtered paths/s on pairs of 12-24 parts, 1 and 2 threads).
// Usage: topomorph_blend_quality [shapes per category = 15] [seed = 2026] [--nearest K = 3]
//        [--paths N = 20] [--inbetweens B = 20] [--category NAME] [--touch X = 0.02] [--no-speed]
//        [--speed-only] [--worst N] [--exact]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "engine/cli/blend_bench.h"

int main(int argc, char** argv) {
  topomorph::engine::BlendBenchOptions o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const auto next = [&] { return argv[++i]; };
    if (std::strcmp(argv[i], "--nearest") == 0 && i + 1 < argc)
      o.nearest = static_cast<std::size_t>(std::atoi(next()));
    else if (std::strcmp(argv[i], "--paths") == 0 && i + 1 < argc)
      o.paths = static_cast<std::size_t>(std::atoi(next()));
    else if (std::strcmp(argv[i], "--inbetweens") == 0 && i + 1 < argc)
      o.inbetweens = static_cast<std::size_t>(std::atoi(next()));
    else if (std::strcmp(argv[i], "--category") == 0 && i + 1 < argc)
      o.category = next();
    else if (std::strcmp(argv[i], "--touch") == 0 && i + 1 < argc)
      o.quality.touch = std::atof(next());
    else if (std::strcmp(argv[i], "--worst") == 0 && i + 1 < argc)
      o.worst = static_cast<std::size_t>(std::atoi(next()));
    else if (std::strcmp(argv[i], "--no-speed") == 0)
      o.measure_speed = false;
    else if (std::strcmp(argv[i], "--speed-only") == 0)
      o.measure_quality = false;
    else if (std::strcmp(argv[i], "--exact") == 0)
      o.exact = true;
    else
      positional.emplace_back(argv[i]);
  }
  if (!positional.empty()) o.count = static_cast<std::size_t>(std::atoi(positional[0].c_str()));
  if (positional.size() > 1) o.seed = static_cast<std::uint64_t>(std::atoll(positional[1].c_str()));
  try {
    nlohmann::json json;
    std::fputs(topomorph::engine::run_blend_bench(o, json).c_str(), stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 64;
  }
  return 0;
}
