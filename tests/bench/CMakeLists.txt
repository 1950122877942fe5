# SPDX-License-Identifier: GPL-3.0-or-later
# Google Benchmark programs: speed is measured here, never asserted in tests.
find_package(benchmark REQUIRED)
add_executable(topomorph_geometry_bench geometry_bench.cpp)
target_link_libraries(topomorph_geometry_bench PRIVATE topomorph_test_support topomorph::core benchmark::benchmark_main)

# Further benchmark programs, each in its own bench file list.
include(geotopo_bench.cmake OPTIONAL)

# Collection analyses (issue 12): quality study on generated collections and speed at n = 2,000.
add_executable(topomorph_analyze_bench analyze_bench.cpp analyze_inputs.cpp)
target_link_libraries(topomorph_analyze_bench PRIVATE topomorph_engine topomorph::warnings)
