# SPDX-License-Identifier: GPL-3.0-or-later
# core/collection: analyses of a collection over stored results; paths relative to core/.
list(APPEND core_sources
  collection/nearest_shapes.cpp)
