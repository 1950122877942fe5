list(APPEND core_sources common/errors.cpp common/rng.cpp)
