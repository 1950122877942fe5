list(APPEND core_sources
  geometry/bspline_basis.cpp
  geometry/bspline_curve.cpp
  geometry/bspline_sheet.cpp
  geometry/frames.cpp
  geometry/triangle_mesh.cpp
  geometry/cgal/cgal_library.cpp
  geometry/cgal/convex_hull.cpp)
