list(APPEND engine_test_sources engine/cli_test.cpp engine/geotopo_flags_test.cpp engine/geotopo_cli_test.cpp engine/disk_full_test.cpp
     engine/cli_rules_test.cpp engine/store_show_test.cpp)
