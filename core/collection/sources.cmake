# SPDX-License-Identifier: GPL-3.0-or-later
# Collection analyses over stored results (issue 12); paths relative to core/.
list(APPEND core_sources
  collection/bridge_paths.cpp
  collection/bridges_from.cpp
  collection/classical_mds.cpp
  collection/collection_distance.cpp
  collection/distance_matrix.cpp
  collection/exploration_map.cpp
  collection/k_medoids.cpp
  collection/medoids.cpp
  collection/nearest_shapes.cpp
  collection/pair_similarity.cpp
  collection/part_class_scores.cpp
  collection/part_clusters.cpp
  collection/part_graph.cpp
  collection/retrieval_scores.cpp
  collection/shape_clusters.cpp
  collection/transitive_correspondence.cpp
  collection/uncovered_share.cpp
  geometry/cgal/delaunay_2.cpp)
