list(APPEND core_test_sources
  core/geometry/bspline_curve_test.cpp
  core/geometry/bspline_sheet_test.cpp
  core/geometry/mesh_and_hull_test.cpp)
