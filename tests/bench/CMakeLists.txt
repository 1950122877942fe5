# SPDX-License-Identifier: GPL-3.0-or-later
# Google Benchmark programs: speed is measured here, never asserted in tests.
find_package(benchmark REQUIRED)
add_executable(topomorph_geometry_bench geometry_bench.cpp)
target_link_libraries(topomorph_geometry_bench PRIVATE topomorph_test_support topomorph::core benchmark::benchmark_main)

# Further benchmark programs, each in its own bench file list.
include(geotopo_bench.cmake OPTIONAL)
include(blend_bench.cmake OPTIONAL)
