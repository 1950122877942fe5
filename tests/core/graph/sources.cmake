list(APPEND core_test_sources core/graph/structure_graph_test.cpp)
