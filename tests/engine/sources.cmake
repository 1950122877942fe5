list(APPEND engine_test_sources engine/cli_test.cpp)
