# SPDX-License-Identifier: GPL-3.0-or-later
# GeoTopo correspondence tests (issue 4); paths relative to tests/.
topomorph_add_test_binary(topomorph_geotopo_tests LABEL fast
  SOURCES
    core/geotopo/energy_test.cpp
    core/geotopo/deform_to_fit_test.cpp
    core/geotopo/correspond_test.cpp
    core/geotopo/cover_unmatched_test.cpp
    core/geotopo/provenance_test.cpp
    core/geotopo/correspondence_task_geotopo_test.cpp
    core/geotopo/self_correspondence_test.cpp
    core/geotopo/expand_groups_test.cpp
    core/geotopo/error_classes_test.cpp
    core/geotopo/fit_geometry_test.cpp
    support/geotopo_pairs.cpp
  LIBS topomorph::core topomorph::storage topomorph::workers)
