# SPDX-License-Identifier: GPL-3.0-or-later
# Ground truth, precision/recall, the baseline matcher, the correspondence task and their CLI.
topomorph_add_test_binary(topomorph_evaluation_tests LABEL fast
  SOURCES
    core/evaluation/baseline_test.cpp
    core/evaluation/correspondence_task_test.cpp
    core/evaluation/ground_truth_test.cpp
    core/evaluation/precision_recall_test.cpp
  LIBS topomorph::core topomorph::storage topomorph::workers topomorph::scheduler)
