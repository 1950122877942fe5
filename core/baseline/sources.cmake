# SPDX-License-Identifier: GPL-3.0-or-later
list(APPEND core_sources
  baseline/correspond_baseline.cpp
  baseline/hausdorff.cpp
  baseline/vertical_reflection.cpp)
