# SPDX-License-Identifier: GPL-3.0-or-later
# workers: one task in, one result record out; pure functions of inputs and seed.
add_library(topomorph_workers STATIC
  correspondence_parameters.cpp
  correspondence_task.cpp
  ingest_task.cpp
  prepared_shapes.cpp)
add_library(topomorph::workers ALIAS topomorph_workers)
target_link_libraries(topomorph_workers PUBLIC topomorph::core)
