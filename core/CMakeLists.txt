# SPDX-License-Identifier: GPL-3.0-or-later
# core: pure algorithms. No file I/O, no threads, no globals.
set(core_sources)
include(common/sources.cmake)
include(geometry/sources.cmake)
include(graph/sources.cmake)
# Domains that arrive with later issues; each folder owns its sources.cmake.
include(synthetic/sources.cmake OPTIONAL)
include(evaluation/sources.cmake OPTIONAL)
include(baseline/sources.cmake OPTIONAL)
include(geotopo/sources.cmake OPTIONAL)
include(collection/sources.cmake OPTIONAL)
include(blend/sources.cmake OPTIONAL)
include(blend/reconstruction_sources.cmake OPTIONAL)
include(ingest/sources.cmake OPTIONAL)
include(render/sources.cmake OPTIONAL)

add_library(topomorph_core STATIC ${core_sources})
add_library(topomorph::core ALIAS topomorph_core)
target_include_directories(topomorph_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topomorph_core
  PUBLIC Eigen3::Eigen topomorph::warnings
  PRIVATE CGAL::CGAL)
