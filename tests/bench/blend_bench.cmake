# SPDX-License-Identifier: GPL-3.0-or-later
# Blending plausibility and speed on the procedural benchmark (issue 10): the study of
# `topomorph bench blend` (engine/cli/blend_bench.h) as a stand-alone program.
add_executable(topomorph_blend_quality blend_quality.cpp)
target_link_libraries(topomorph_blend_quality PRIVATE topomorph_engine topomorph::warnings)
# Filtered paths only, on consecutive generated pairs (cheap set-up for callgrind profiles).
add_executable(topomorph_blend_path_bench blend_path_bench.cpp)
target_link_libraries(topomorph_blend_path_bench PRIVATE topomorph::core topomorph::storage topomorph::warnings)
