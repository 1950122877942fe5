# SPDX-License-Identifier: GPL-3.0-or-later
# Result store and scheduler tests (issue 5): unit tests of the store, and real-process runs.
topomorph_add_test_binary(topomorph_store_tests LABEL fast
  SOURCES integration/result_store_test.cpp
  LIBS topomorph::storage)
