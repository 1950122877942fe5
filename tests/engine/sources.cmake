list(APPEND engine_test_sources engine/blend_cli_test.cpp engine/cli_test.cpp engine/geotopo_flags_test.cpp engine/geotopo_cli_test.cpp)
# Meshes on demand and structure transfer (issue 10).
list(APPEND engine_test_sources engine/mesh_cli_test.cpp)
list(APPEND engine_test_sources engine/disk_full_test.cpp engine/cli_rules_test.cpp engine/store_show_test.cpp)
# One table of bad inputs through the real binary (issue 14).
list(APPEND engine_test_sources engine/bad_input_table_test.cpp)
list(APPEND engine_test_sources engine/bench_launch_test.cpp)
