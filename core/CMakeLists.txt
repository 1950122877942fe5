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

# The CGAL firewall translation units (geometry/cgal/) form their own object library, in every
# configuration, with exactly topomorph_core's compile flags: the sanitizer configuration leaves
# them uninstrumented (TOPOMORPH_UNINSTRUMENTED, top-level CMakeLists.txt) so that ccache serves
# them from the main build instead of compiling ~40 s / 1.6 GB units a second time.
set(core_cgal_sources ${core_sources})
list(FILTER core_cgal_sources INCLUDE REGEX "^geometry/cgal/")
list(FILTER core_sources EXCLUDE REGEX "^geometry/cgal/")
add_library(topomorph_core_cgal OBJECT ${core_cgal_sources})
target_include_directories(topomorph_core_cgal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topomorph_core_cgal
  PUBLIC Eigen3::Eigen topomorph::warnings
  PRIVATE CGAL::CGAL)
set_target_properties(topomorph_core_cgal PROPERTIES TOPOMORPH_UNINSTRUMENTED ON)

add_library(topomorph_core STATIC ${core_sources} $<TARGET_OBJECTS:topomorph_core_cgal>)
add_library(topomorph::core ALIAS topomorph_core)
target_include_directories(topomorph_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topomorph_core
  PUBLIC Eigen3::Eigen topomorph::warnings
  PRIVATE CGAL::CGAL)
