// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: precision and recall of a predicted part correspondence (thesis §3.6.2,
// "Correspondence measure by precision+recall").
#pragma once

#include <cstddef>
#include <vector>

#include "core/evaluation/ground_truth.h"

namespace topomorph {

/// The score of one predicted pair set M against one ground truth G, with R = M ∩ G:
/// precision |R| / |M|, recall |R| / |G|.
///
/// Edge cases (a ratio over an empty set): both sets empty → precision = recall = 1 (nothing to
/// find and nothing claimed is a perfect answer); exactly one set empty → precision = recall = 0
/// (R is empty, so the defined ratio is 0, and the undefined one is taken as 0 too, so predicting
/// nothing never earns precision and predicting into an empty truth never earns recall). The
/// counts are kept, so other conventions can be recomputed.
struct PairScore {
  std::size_t predicted = 0;  ///< |M|
  std::size_t truth = 0;      ///< |G|
  std::size_t correct = 0;    ///< |R|
  double precision = 0.0;
  double recall = 0.0;
  bool operator==(const PairScore&) const = default;
};

/// Scores M against G. Duplicates in either list count once; order does not matter.
[[nodiscard]] PairScore score_pairs(std::vector<PartPair> predicted, std::vector<PartPair> truth);

/// One ordered shape pair scored at both ground-truth levels.
struct PairEvaluation {
  PairScore fine;
  PairScore coarse;
  bool operator==(const PairEvaluation&) const = default;
};

/// Scores `predicted` (source part, target part) pairs against the label ground truth of the two
/// shapes at the fine and the coarse level (see ground_truth_pairs).
/// \pre every PartId in `predicted` indexes `source` / `target` labels. \throw InvalidInput otherwise.
[[nodiscard]] PairEvaluation evaluate_pair(const std::vector<PartPair>& predicted, const PartLabels& source,
                                           const PartLabels& target);

}  // namespace topomorph
