# SPDX-License-Identifier: GPL-3.0-or-later
# topomorph: topology-varying correspondence and blending of man-made 3D shapes.
cmake_minimum_required(VERSION 3.25)

find_program(TOPOMORPH_CCACHE ccache)
if(TOPOMORPH_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${TOPOMORPH_CCACHE}")
  set(CMAKE_C_COMPILER_LAUNCHER "${TOPOMORPH_CCACHE}")
endif()

project(topomorph VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TOPOMORPH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TOPOMORPH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TOPOMORPH_STRICT "Treat warnings as errors" OFF)
if(DEFINED ENV{CI})
  set(TOPOMORPH_STRICT ON CACHE BOOL "Treat warnings as errors" FORCE)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer (deploy/sanitize.sh builds it in its own folder,
# build-sanitize, and runs the fast tests there). UBSan findings abort the test
# (-fno-sanitize-recover), so a finding fails CI rather than scrolling past.
# Every target is instrumented except those whose TOPOMORPH_UNINSTRUMENTED property is set: the CGAL
# firewall object library (core/CMakeLists.txt), whose translation units are almost all CGAL/Boost
# template code (~40 s and 1.6 GB each). They keep exactly the main build's command line, so ccache
# serves them from the main build of the same CI run; their callers (the rest of core and every
# test) stay instrumented, so what they return is checked where it is used. Instrumented code is
# compiled at -O1 (after the build type's -O3, so it wins): faster to build and run, and it keeps
# the stack traces exact.
option(TOPOMORPH_SANITIZE "Build with ASan + UBSan (use a separate build folder)" OFF)
if(TOPOMORPH_SANITIZE)
  set(topomorph_instrumented "$<NOT:$<BOOL:$<TARGET_PROPERTY:TOPOMORPH_UNINSTRUMENTED>>>")
  add_compile_options("$<${topomorph_instrumented}:-fsanitize=address,undefined;-fno-sanitize-recover=all;-fno-omit-frame-pointer;-O1>")
  add_link_options(-fsanitize=address,undefined)
  # GCC 12's -Wmaybe-uninitialized fires inside CGAL's and Boost's headers (boost::optional in
  # Labeled_mesh_domain_3) once ASan instruments them: false positives of this configuration only.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options("$<${topomorph_instrumented}:-Wno-maybe-uninitialized>")
  endif()
endif()

# libFuzzer targets (tests/fuzz; deploy/fuzz.sh SECONDS configures build-fuzz with clang and runs
# them). Everything is built with coverage instrumentation and ASan + UBSan.
option(TOPOMORPH_FUZZ "Build the libFuzzer targets (clang only; use a separate build folder)" OFF)
if(TOPOMORPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TOPOMORPH_FUZZ needs clang (libFuzzer): CC=clang-14 CXX=clang++-14, or deploy/fuzz.sh")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# The warning policy every target carries (Taskflow's error_settings).
add_library(topomorph_warnings INTERFACE)
add_library(topomorph::warnings ALIAS topomorph_warnings)
# GCC 12 at -O2/-O3 reports false -Wrestrict errors inside std::string concatenation
# (GCC bugs 105329, 105651), so that one warning is off for GCC 12.
target_compile_options(topomorph_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>
  $<$<BOOL:${TOPOMORPH_STRICT}>:-Werror>)

# Every dependency is found the way Debian 12 ships it (see ../shared/design/ECOSYSTEM-NOTES.md).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(pugixml REQUIRED)

include_directories(${PROJECT_SOURCE_DIR})

add_subdirectory(core)
add_subdirectory(storage)
add_subdirectory(workers)
add_subdirectory(scheduler)
add_subdirectory(proto)
add_subdirectory(engine)

if(TOPOMORPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(TOPOMORPH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
