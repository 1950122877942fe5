# SPDX-License-Identifier: GPL-3.0-or-later
# storage: every byte on disk — shape formats, labels, predictions and the HDF5 result store.
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(ZLIB REQUIRED)  # direct chunk writes deflate as HDF5's filter does (hdf5_file.cpp)

add_library(topomorph_storage STATIC
  # shape and label formats
  blend_provenance.cpp
  correspondence_json.cpp
  correspondence_txt.cpp
  labelled_collection.cpp
  labels_io.cpp
  native_graph.cpp
  obj_io.cpp
  mesh_io.cpp
  off_io.cpp
  ply_io.cpp
  shape_collection.cpp
  shape_io.cpp
  text_parse.cpp
  topoblender_xml.cpp
  # pictures (Cairo stays in this one file)
  cairo_canvas.cpp
  report_html.cpp
  # files and the run mechanism shared by every run kind
  batch_file.cpp
  batch_log.cpp
  durable_file.cpp
  file_util.cpp
  hdf5_file.cpp
  hdf5_library.cpp
  run_journal.cpp
  run_parameters.cpp
  # the all-pairs and blend runs and the store's readers
  allpairs_manifest.cpp
  allpairs_store.cpp
  blend_reader.cpp
  blend_run_progress.cpp
  blend_run_check.cpp
  blend_graph_codec.cpp
  blend_record.cpp
  blend_store.cpp
  pair_record.cpp
  store_check.cpp
  store_info.cpp
  store_labels.cpp
  store_reader.cpp
  # the analysis run of a store
  analysis_check.cpp
  analysis_manifest.cpp
  analysis_store.cpp)
add_library(topomorph::storage ALIAS topomorph_storage)
target_link_libraries(topomorph_storage
  PUBLIC topomorph::core
  PRIVATE pugixml::pugixml nlohmann_json::nlohmann_json HDF5::HDF5 fmt::fmt PkgConfig::XXHASH PkgConfig::CAIRO ZLIB::ZLIB)
