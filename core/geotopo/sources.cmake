# SPDX-License-Identifier: GPL-3.0-or-later
# GeoTopo correspondence (issue 4); paths relative to core/.
list(APPEND core_sources
  geotopo/beam_search.cpp
  geotopo/correspond.cpp
  geotopo/cover_unmatched.cpp
  geotopo/deform_to_fit.cpp
  geotopo/deformed_shape.cpp
  geotopo/expand_groups.cpp
  geotopo/energy.cpp
  geotopo/fit_geometry.cpp
  geotopo/geotopo_option_table.cpp
  geotopo/propagate_proximity.cpp
  geotopo/propagate_symmetry.cpp
  geotopo/shape_samples.cpp)
