# SPDX-License-Identifier: GPL-3.0-or-later
# Meshes on demand for blending and structure transfer (issue 10, surface side); paths relative
# to core/. The CGAL firewall files are the only ones that include CGAL.
list(APPEND core_sources
  blend/inbetween_mesh.cpp
  blend/part_surface.cpp
  blend/point_implicit.cpp
  blend/reconstruct_part.cpp
  blend/skeleton_frames.cpp
  blend/structure_transfer.cpp
  geometry/cgal/aabb_mesh.cpp
  geometry/cgal/poisson_reconstruction.cpp
  geometry/cgal/surface_reconstruction.cpp)
# CGAL's Poisson reconstruction solves with Eigen only when told Eigen is there.
set_source_files_properties(geometry/cgal/poisson_reconstruction.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
