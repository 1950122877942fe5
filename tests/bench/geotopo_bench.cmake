# SPDX-License-Identifier: GPL-3.0-or-later
# GeoTopo speed (Google Benchmark) and the quality table on the procedural benchmark (issue 4).
add_executable(topomorph_geotopo_bench geotopo_bench.cpp)
target_link_libraries(topomorph_geotopo_bench PRIVATE topomorph_test_support topomorph::core topomorph::storage benchmark::benchmark_main)
add_executable(topomorph_geotopo_quality geotopo_quality.cpp)
# The quality program takes the CLI's own GeoTopo flags (engine/cli/geotopo_flags.h).
target_link_libraries(topomorph_geotopo_quality PRIVATE topomorph::core topomorph_engine topomorph::warnings)
