# SPDX-License-Identifier: GPL-3.0-or-later
# Ground truth, precision/recall, the baseline matcher, the correspondence task and their CLI.
topomorph_add_test_binary(topomorph_evaluation_tests LABEL fast
  SOURCES
    core/evaluation/baseline_test.cpp
    core/evaluation/cli_test.cpp
    core/evaluation/correspondence_json_test.cpp
    core/evaluation/correspondence_task_test.cpp
    core/evaluation/ground_truth_test.cpp
    core/evaluation/precision_recall_test.cpp
  LIBS topomorph::core topomorph::storage topomorph::workers topomorph::scheduler nlohmann_json::nlohmann_json)
add_dependencies(topomorph_evaluation_tests topomorph)
