# SPDX-License-Identifier: GPL-3.0-or-later
# Blending core tests (issue 10); paths relative to tests/.
topomorph_add_test_binary(topomorph_blend_tests LABEL fast
  SOURCES
    core/blend/augmented_graph_test.cpp
    core/blend/blend_errors_test.cpp
    core/blend/blend_fixtures.cpp
    core/blend/blend_ops_test.cpp
    core/blend/distinct_test.cpp
    core/blend/inbetween_test.cpp
    core/blend/part_alignment_test.cpp
    core/blend/part_and_recursive_blend_test.cpp
    core/blend/plausibility_test.cpp
    core/blend/sample_paths_test.cpp
  LIBS topomorph::core topomorph::storage)
