# SPDX-License-Identifier: GPL-3.0-or-later
# core/synthetic: procedural benchmark collections (issue 3), their meshes, and `topomorph generate`.
topomorph_add_test_binary(topomorph_synthetic_tests LABEL fast
  SOURCES
    core/synthetic/generators_test.cpp
    core/synthetic/meshes_test.cpp
    core/synthetic/round_trip_test.cpp
  LIBS topomorph::core topomorph::storage)
# The CLI test runs the real binary.
add_dependencies(topomorph_synthetic_tests topomorph)
