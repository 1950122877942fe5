# SPDX-License-Identifier: GPL-3.0-or-later
# ingest (issue 16): segmented part meshes → structure graphs. Paths relative to core/.
# The two CGAL firewall files cost ~40 s each to compile; nothing else here includes CGAL.
list(APPEND core_sources
  geometry/cgal/mesh_proximity.cpp
  geometry/cgal/skeletonize.cpp
  ingest/classify_part.cpp
  ingest/curve_path.cpp
  ingest/detect_contacts.cpp
  ingest/detect_groups.cpp
  ingest/fit_curve.cpp
  ingest/fit_sheet.cpp
  ingest/ingest_agreement.cpp
  ingest/ingest_shape.cpp
  ingest/mesh_check.cpp)
