// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: per-category means of pair scores.
#include "core/evaluation/evaluation_table.h"

#include <algorithm>

namespace topomorph {

EvaluationTable tabulate(const std::vector<ScoredPair>& pairs) {
  EvaluationTable table;
  // Sums first, means at the end; categories keep the order in which they first appear.
  for (const ScoredPair& p : pairs) {
    auto row = std::find_if(table.categories.begin(), table.categories.end(),
                            [&](const CategoryScore& c) { return c.category == p.category; });
    if (row == table.categories.end()) {
      table.categories.push_back(CategoryScore{.category = p.category, .pairs = 0, .failed = 0, .fine = {}, .coarse = {}});
      row = std::prev(table.categories.end());
    }
    ++row->pairs;
    if (p.failed) ++row->failed;
    row->fine.precision += p.evaluation.fine.precision;
    row->fine.recall += p.evaluation.fine.recall;
    row->coarse.precision += p.evaluation.coarse.precision;
    row->coarse.recall += p.evaluation.coarse.recall;
  }
  table.mean.category = "mean";
  for (CategoryScore& row : table.categories) {
    const double n = static_cast<double>(row.pairs);
    for (MeanScore* m : {&row.fine, &row.coarse}) {
      m->precision /= n;
      m->recall /= n;
    }
    table.mean.pairs += row.pairs;
    table.mean.failed += row.failed;
    table.mean.fine.precision += row.fine.precision;
    table.mean.fine.recall += row.fine.recall;
    table.mean.coarse.precision += row.coarse.precision;
    table.mean.coarse.recall += row.coarse.recall;
  }
  if (!table.categories.empty()) {
    const double n = static_cast<double>(table.categories.size());
    for (MeanScore* m : {&table.mean.fine, &table.mean.coarse}) {
      m->precision /= n;
      m->recall /= n;
    }
  }
  return table;
}

}  // namespace topomorph
