# SPDX-License-Identifier: GPL-3.0-or-later
# One GoogleTest binary per layer; labels: fast, slow, mpi, grpc.
include(GoogleTest)

# Tests read the authors' chair pair from ../shared/data (never copied into the repo); the
# TOPOMORPH_SHARED_DATA environment variable overrides the folder at run time.
get_filename_component(default_shared_data "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_library(topomorph_test_support STATIC support/shared_data.cpp support/graph_builders.cpp support/temp_dir.cpp)
target_link_libraries(topomorph_test_support PUBLIC topomorph::core GTest::gtest)
target_compile_definitions(topomorph_test_support PUBLIC
  TOPOMORPH_DEFAULT_SHARED_DATA="${default_shared_data}"
  TOPOMORPH_BINARY="$<TARGET_FILE:topomorph>"
  TOPOMORPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# topomorph_add_test_binary(name LABEL label SOURCES ... LIBS ...)
function(topomorph_add_test_binary name)
  cmake_parse_arguments(arg "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE topomorph_test_support ${arg_LIBS} GTest::gtest_main GTest::gmock topomorph::warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${arg_LABEL})
endfunction()

set(core_test_sources)
include(core/common/sources.cmake)
include(core/geometry/sources.cmake)
include(core/graph/sources.cmake)
topomorph_add_test_binary(topomorph_core_tests LABEL fast SOURCES ${core_test_sources} LIBS topomorph::core)

set(storage_test_sources)
include(storage/sources.cmake)
topomorph_add_test_binary(topomorph_storage_tests LABEL fast SOURCES ${storage_test_sources} LIBS topomorph::storage nlohmann_json::nlohmann_json HDF5::HDF5)

set(workers_test_sources)
include(workers/sources.cmake)
topomorph_add_test_binary(topomorph_workers_tests LABEL fast SOURCES ${workers_test_sources} LIBS topomorph::workers)

set(scheduler_test_sources)
include(scheduler/sources.cmake)
topomorph_add_test_binary(topomorph_scheduler_tests LABEL fast SOURCES ${scheduler_test_sources} LIBS topomorph::scheduler topomorph::workers)

set(engine_test_sources)
include(engine/sources.cmake)
topomorph_add_test_binary(topomorph_engine_tests LABEL fast SOURCES ${engine_test_sources} LIBS topomorph_engine)
add_dependencies(topomorph_engine_tests topomorph)

# Further test binaries, one per domain, each defined in its own folder's tests.cmake.
include(core/synthetic/tests.cmake OPTIONAL)
include(core/evaluation/tests.cmake OPTIONAL)
include(core/geotopo/tests.cmake OPTIONAL)
include(core/blend/tests.cmake OPTIONAL)
include(core/blend/reconstruction_tests.cmake OPTIONAL)
include(core/collection/tests.cmake OPTIONAL)
include(core/ingest/tests.cmake OPTIONAL)
include(render/tests.cmake OPTIONAL)
include(integration/tests.cmake OPTIONAL)
include(service/tests.cmake OPTIONAL)

# Fuzz regressions (issue 14): every libFuzzer target's entry point, linked with a replay driver,
# runs over its kept findings (tests/fuzz/regressions/TARGET) and the bad-input fixtures.
set(topomorph_fuzz_replays labels:regressions/labels topoblender_xml:storage/malformed native_graph:storage/malformed
    correspondence_txt:storage/malformed/truncated_correspondence.txt)
foreach(entry IN LISTS topomorph_fuzz_replays)
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 target)
  list(GET parts 1 inputs)
  if(inputs MATCHES "^regressions/")
    set(inputs "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${inputs}")
  else()
    set(inputs "${CMAKE_CURRENT_SOURCE_DIR}/${inputs}")
  endif()
  add_executable(fuzz_replay_${target} fuzz/fuzz_${target}.cpp fuzz/fuzz_replay_main.cpp)
  target_include_directories(fuzz_replay_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_replay_${target} PRIVATE topomorph::storage topomorph::warnings)
  add_test(NAME fuzz.replay.${target} COMMAND fuzz_replay_${target} ${inputs})
  set_tests_properties(fuzz.replay.${target} PROPERTIES LABELS fast)
endforeach()

# Static checks (deploy/lint.sh): formatting, include direction, the clang-tidy profile. The profile
# runs in four shares of ≈ 150-450 CPU s each (NAME=DIR:DIR...), so that no single test nears its
# timeout on a loaded machine (one engine share took 1,172 s of wall beside the suite); their COST
# makes ctest start them first, so they do not trail the suite.
foreach(check format layering)
  add_test(NAME lint.${check} COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/lint.sh ${check} ${CMAKE_BINARY_DIR})
  set_tests_properties(lint.${check} PROPERTIES LABELS lint TIMEOUT 1200)
endforeach()
foreach(share storage=storage engine_cli=engine/cli engine_service=engine/service:engine/main.cpp workers_scheduler=workers:scheduler)
  string(REGEX REPLACE "=.*" "" name "${share}")
  string(REGEX REPLACE "^[^=]*=" "" dirs "${share}")
  string(REPLACE ":" ";" dirs "${dirs}")
  add_test(NAME lint.tidy.${name} COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/lint.sh tidy ${CMAKE_BINARY_DIR} ${dirs})
  set_tests_properties(lint.tidy.${name} PROPERTIES LABELS lint TIMEOUT 1800 COST 1000)
endforeach()

if(TOPOMORPH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
