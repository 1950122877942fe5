# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer targets (TOPOMORPH_FUZZ=ON, clang; deploy/fuzz.sh configures build-fuzz and runs them).
# Every reader of untrusted bytes has one: shape graphs (XML, JSON), meshes (OBJ, PLY, OFF),
# correspondence.txt, labels, and the run's own codecs (pair records, task outcomes, the journal).
#
# The readers are compiled here from their sources, with the few core files they stand on, rather
# than through the storage and core libraries: those hold CGAL, HDF5 and the ingest code, which the
# readers never call and which would triple the instrumented build.
set(topomorph_fuzz_reader_sources
  core/common/errors.cpp core/common/rng.cpp
  core/geometry/bspline_basis.cpp core/geometry/bspline_curve.cpp core/geometry/bspline_sheet.cpp
  core/geometry/frames.cpp core/geometry/triangle_mesh.cpp
  core/graph/contact.cpp core/graph/correspondence.cpp core/graph/detect_symmetry.cpp core/graph/part.cpp
  core/graph/shape_summary.cpp core/graph/structure_graph.cpp core/graph/symmetry_group.cpp core/graph/validate.cpp
  storage/topoblender_xml.cpp storage/native_graph.cpp storage/obj_io.cpp storage/ply_io.cpp storage/off_io.cpp
  storage/correspondence_txt.cpp storage/labels_io.cpp storage/pair_record.cpp storage/run_journal.cpp
  storage/text_parse.cpp storage/file_util.cpp storage/durable_file.cpp
  scheduler/task_outcome.cpp)
list(TRANSFORM topomorph_fuzz_reader_sources PREPEND "${PROJECT_SOURCE_DIR}/")
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZ_XXHASH REQUIRED IMPORTED_TARGET libxxhash)
add_library(topomorph_fuzz_readers STATIC ${topomorph_fuzz_reader_sources})
target_include_directories(topomorph_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topomorph_fuzz_readers PUBLIC Eigen3::Eigen pugixml::pugixml nlohmann_json::nlohmann_json fmt::fmt
                                                    PkgConfig::FUZZ_XXHASH)

set(topomorph_fuzz_targets topoblender_xml native_graph mesh correspondence_txt labels pair_record task_outcome journal)
add_custom_target(topomorph_fuzzers)
foreach(name IN LISTS topomorph_fuzz_targets)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE topomorph_fuzz_readers)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(topomorph_fuzzers fuzz_${name})
endforeach()
