# SPDX-License-Identifier: GPL-3.0-or-later
# Result store and scheduler tests (issue 5): unit tests of the store, and real-process runs.
topomorph_add_test_binary(topomorph_store_tests LABEL fast
  SOURCES integration/result_store_test.cpp
  LIBS topomorph::storage)

# Real processes on real files: plain and mpirun runs of the topomorph binary, kill -9, resume.
topomorph_add_test_binary(topomorph_integration_tests LABEL mpi
  SOURCES integration/allpairs_process_test.cpp
  LIBS topomorph::storage nlohmann_json::nlohmann_json)
add_dependencies(topomorph_integration_tests topomorph)

# `topomorph analyze` on real stores: real allpairs and analyze processes, h5ls / h5dump, store check.
topomorph_add_test_binary(topomorph_analyze_tests LABEL fast
  SOURCES integration/analyze_process_test.cpp
  LIBS topomorph::storage nlohmann_json::nlohmann_json)
add_dependencies(topomorph_analyze_tests topomorph)

# `topomorph blends` on a real store (issue 11): threads and mpirun ranks byte-identical, kill -9 of
# a rank then --resume, pairs files, store info / check of blend runs, mesh --pair.
topomorph_add_test_binary(topomorph_blends_tests LABEL mpi
  SOURCES integration/blends_process_test.cpp
  LIBS topomorph::storage topomorph::core nlohmann_json::nlohmann_json)
add_dependencies(topomorph_blends_tests topomorph)
