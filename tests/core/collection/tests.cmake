# SPDX-License-Identifier: GPL-3.0-or-later
# Collection analyses (issue 12); paths relative to tests/.
topomorph_add_test_binary(topomorph_collection_tests LABEL fast
  SOURCES
    core/collection/bridge_paths_test.cpp
    core/collection/bridges_from_test.cpp
    core/collection/classical_mds_test.cpp
    core/collection/collection_distance_test.cpp
    core/collection/distance_matrix_test.cpp
    core/collection/exploration_map_test.cpp
    core/collection/medoids_test.cpp
    core/collection/pair_similarity_test.cpp
    core/collection/part_clusters_test.cpp
    core/collection/retrieval_scores_test.cpp
    core/collection/scale_workload_test.cpp
    core/collection/shape_clusters_test.cpp
    core/collection/transitive_correspondence_test.cpp
  LIBS topomorph::core)
