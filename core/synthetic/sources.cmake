list(APPEND core_sources
  synthetic/collection.cpp
  synthetic/generate_airplane.cpp
  synthetic/generate_bed.cpp
  synthetic/generate_chair.cpp
  synthetic/generate_table.cpp
  synthetic/generate_velocipede.cpp
  synthetic/plate_mesh.cpp
  synthetic/scale_workload.cpp
  synthetic/shape_builder.cpp
  synthetic/spline_shapes.cpp
  synthetic/tube_mesh.cpp)
