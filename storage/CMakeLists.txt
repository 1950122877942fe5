# SPDX-License-Identifier: GPL-3.0-or-later
# storage: every byte on disk — shape formats and (later) the HDF5 result store.
add_library(topomorph_storage STATIC
  correspondence_txt.cpp
  correspondence_json.cpp labelled_collection.cpp
  file_util.cpp
  labels_io.cpp
  native_graph.cpp
  obj_io.cpp
  mesh_io.cpp off_io.cpp ply_io.cpp
  shape_io.cpp
  text_parse.cpp
  topoblender_xml.cpp
  hdf5_library.cpp)
add_library(topomorph::storage ALIAS topomorph_storage)
target_link_libraries(topomorph_storage
  PUBLIC topomorph::core
  PRIVATE pugixml::pugixml nlohmann_json::nlohmann_json HDF5::HDF5)
target_sources(topomorph_storage PRIVATE hdf5_file.cpp result_store.cpp)  # the HDF5 result store (issue 5)
target_link_libraries(topomorph_storage PRIVATE fmt::fmt)
