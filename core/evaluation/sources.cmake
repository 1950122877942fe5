# SPDX-License-Identifier: GPL-3.0-or-later
list(APPEND core_sources
  evaluation/evaluation_table.cpp
  evaluation/ground_truth.cpp
  evaluation/precision_recall.cpp)
