# SPDX-License-Identifier: GPL-3.0-or-later
# Meshes on demand and structure transfer (issue 10, surface side); paths relative to tests/.
# The fixtures are shared with tests/bench/reconstruction_bench.
add_library(topomorph_reconstruction_fixtures STATIC core/blend/reconstruction_fixtures.cpp)
target_link_libraries(topomorph_reconstruction_fixtures PUBLIC topomorph::core topomorph::warnings)
topomorph_add_test_binary(topomorph_reconstruction_tests LABEL fast
  SOURCES
    core/blend/reconstruction_frames_test.cpp
    core/blend/reconstruction_part_test.cpp
    core/blend/reconstruction_deform_test.cpp
    core/blend/reconstruction_transfer_test.cpp
    core/blend/reconstruction_inbetween_test.cpp
  LIBS topomorph_reconstruction_fixtures topomorph::core topomorph::storage)
