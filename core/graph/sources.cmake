list(APPEND core_sources
  graph/contact.cpp
  graph/correspondence.cpp
  graph/detect_symmetry.cpp
  graph/part.cpp
  graph/shape_summary.cpp
  graph/structure_graph.cpp
  graph/symmetry_group.cpp
  graph/validate.cpp)
