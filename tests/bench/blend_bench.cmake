# SPDX-License-Identifier: GPL-3.0-or-later
# Blending plausibility and speed on the procedural benchmark (issue 10). oneTBB is used by the
# program only, for the 1 vs 2 thread figures (the core stays thread-free).
add_executable(topomorph_blend_quality blend_quality.cpp)
target_link_libraries(topomorph_blend_quality PRIVATE topomorph::core topomorph::warnings TBB::tbb)
