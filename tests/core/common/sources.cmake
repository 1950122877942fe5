list(APPEND core_test_sources core/common/rng_test.cpp)
