// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: per-category means of pair scores, the rows of a table like the thesis' Table 3.3.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/evaluation/precision_recall.h"

namespace topomorph {

/// One scored ordered pair of shapes of one category.
struct ScoredPair {
  std::string category;
  PairEvaluation evaluation;
  bool failed = false;  ///< the matcher failed on this pair; it is scored as an empty prediction
};

/// Mean precision and recall over a set of pairs.
struct MeanScore {
  double precision = 0.0;
  double recall = 0.0;
  bool operator==(const MeanScore&) const = default;
};

/// One table row: a category (or the mean row) at both levels.
struct CategoryScore {
  std::string category;
  std::size_t pairs = 0;   ///< ordered pairs averaged over
  std::size_t failed = 0;  ///< of which the matcher failed
  MeanScore fine;
  MeanScore coarse;
  bool operator==(const CategoryScore&) const = default;
};

/// Per-category rows plus the mean row.
struct EvaluationTable {
  std::vector<CategoryScore> categories;  ///< in order of first appearance in the input
  CategoryScore mean;                     ///< category "mean": the unweighted mean of the rows
};

/// Averages precision and recall over the ordered pairs of each category (thesis §3.6.2: "averaged
/// over sets of shape pairs"). The mean row averages the category rows, so every category weighs
/// the same whatever its pair count; its `pairs` and `failed` are totals. An empty input gives no
/// rows and a zero mean row.
[[nodiscard]] EvaluationTable tabulate(const std::vector<ScoredPair>& pairs);

}  // namespace topomorph
