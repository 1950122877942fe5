# SPDX-License-Identifier: GPL-3.0-or-later
# ingest (issue 16): segmented part meshes → structure graphs, and the mesh readers it relies on.
topomorph_add_test_binary(topomorph_ingest_tests LABEL fast
  SOURCES
    core/ingest/mesh_io_test.cpp
    core/ingest/part_decisions_test.cpp
    core/ingest/ingest_shape_test.cpp
    core/ingest/ingest_cli_test.cpp
  LIBS topomorph::core topomorph::storage)
# The CLI test runs the real binary.
add_dependencies(topomorph_ingest_tests topomorph)
