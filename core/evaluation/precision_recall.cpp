// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: precision and recall of a predicted part correspondence.
#include "core/evaluation/precision_recall.h"

#include <algorithm>
#include <iterator>
#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {

void sort_unique(std::vector<PartPair>& pairs) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
}

}  // namespace

PairScore score_pairs(std::vector<PartPair> predicted, std::vector<PartPair> truth) {
  sort_unique(predicted);
  sort_unique(truth);
  std::vector<PartPair> common;
  std::set_intersection(predicted.begin(), predicted.end(), truth.begin(), truth.end(), std::back_inserter(common));
  PairScore score{
      .predicted = predicted.size(), .truth = truth.size(), .correct = common.size(), .precision = 0.0, .recall = 0.0};
  if (score.predicted == 0 && score.truth == 0) {
    score.precision = score.recall = 1.0;
  } else if (score.predicted > 0 && score.truth > 0) {
    score.precision = static_cast<double>(score.correct) / static_cast<double>(score.predicted);
    score.recall = static_cast<double>(score.correct) / static_cast<double>(score.truth);
  }
  return score;
}

PairEvaluation evaluate_pair(const std::vector<PartPair>& predicted, const PartLabels& source, const PartLabels& target) {
  for (const auto& [s, t] : predicted) {
    TOPOMORPH_CHECK(source.contains(s), "predicted pair names source part " + std::to_string(s.value) + " of a shape with " +
                                            std::to_string(source.size()) + " labelled parts");
    TOPOMORPH_CHECK(target.contains(t), "predicted pair names target part " + std::to_string(t.value) + " of a shape with " +
                                            std::to_string(target.size()) + " labelled parts");
  }
  return {.fine = score_pairs(predicted, ground_truth_pairs(source, target, LabelLevel::Fine)),
          .coarse = score_pairs(predicted, ground_truth_pairs(source, target, LabelLevel::Coarse))};
}

}  // namespace topomorph
