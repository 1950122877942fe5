// SPDX-License-Identifier: GPL-3.0-or-later
// Precision/recall arithmetic and per-category tables on hand-built cases.
#include "core/evaluation/precision_recall.h"

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/evaluation/evaluation_table.h"

namespace topomorph {
namespace {

std::vector<PartPair> pairs(std::initializer_list<std::pair<int, int>> items) {
  std::vector<PartPair> out;
  for (auto [s, t] : items) out.emplace_back(PartId(s), PartId(t));
  return out;
}

TEST(PrecisionRecall, CountsAndRatios) {
  const auto score = score_pairs(pairs({{0, 0}, {1, 1}, {1, 2}}), pairs({{0, 0}, {1, 2}, {2, 2}, {3, 3}}));
  EXPECT_EQ(score.predicted, 3u);
  EXPECT_EQ(score.truth, 4u);
  EXPECT_EQ(score.correct, 2u);
  EXPECT_DOUBLE_EQ(score.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(score.recall, 0.5);
}

TEST(PrecisionRecall, DuplicatesAndOrderDoNotMatter) {
  const auto a = score_pairs(pairs({{1, 2}, {0, 0}, {1, 2}}), pairs({{0, 0}, {0, 0}, {5, 5}}));
  EXPECT_EQ(a.predicted, 2u);
  EXPECT_EQ(a.truth, 2u);
  EXPECT_EQ(a.correct, 1u);
  EXPECT_DOUBLE_EQ(a.precision, 0.5);
  EXPECT_DOUBLE_EQ(a.recall, 0.5);
}

TEST(PrecisionRecall, EmptySets) {
  const auto both = score_pairs({}, {});
  EXPECT_DOUBLE_EQ(both.precision, 1.0);
  EXPECT_DOUBLE_EQ(both.recall, 1.0);
  const auto nothing_predicted = score_pairs({}, pairs({{0, 0}}));
  EXPECT_DOUBLE_EQ(nothing_predicted.precision, 0.0);
  EXPECT_DOUBLE_EQ(nothing_predicted.recall, 0.0);
  EXPECT_EQ(nothing_predicted.truth, 1u);
  const auto nothing_true = score_pairs(pairs({{0, 0}}), {});
  EXPECT_DOUBLE_EQ(nothing_true.precision, 0.0);
  EXPECT_DOUBLE_EQ(nothing_true.recall, 0.0);
  const auto perfect = score_pairs(pairs({{0, 1}}), pairs({{0, 1}}));
  EXPECT_DOUBLE_EQ(perfect.precision, 1.0);
  EXPECT_DOUBLE_EQ(perfect.recall, 1.0);
}

TEST(PrecisionRecall, EvaluatePairUsesBothLevels) {
  PartLabels a, b;
  for (const char* l : {"seat", "leg.front.left", "leg.front.right"}) a.push_back(l);
  for (const char* l : {"seat", "leg.front.left", "leg.front.right"}) b.push_back(l);
  // Legs crossed: wrong at the fine level, right at the coarse level.
  const auto e = evaluate_pair(pairs({{0, 0}, {1, 2}, {2, 1}}), a, b);
  EXPECT_DOUBLE_EQ(e.fine.precision, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(e.fine.recall, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(e.coarse.precision, 1.0);
  EXPECT_DOUBLE_EQ(e.coarse.recall, 3.0 / 5.0);  // coarse G: seat↔seat and 2 × 2 legs
  EXPECT_THROW((void)evaluate_pair(pairs({{0, 7}}), a, b), InvalidInput);
}

TEST(EvaluationTable, MeansPerCategoryAndOverCategories) {
  const auto scored = [](const char* category, double fp, double fr, double cp, double cr, bool failed = false) {
    ScoredPair p;
    p.category = category;
    p.evaluation.fine.precision = fp;
    p.evaluation.fine.recall = fr;
    p.evaluation.coarse.precision = cp;
    p.evaluation.coarse.recall = cr;
    p.failed = failed;
    return p;
  };
  const auto table = tabulate({scored("chair", 1.0, 0.5, 1.0, 1.0), scored("table", 0.2, 0.2, 0.4, 0.4),
                               scored("chair", 0.5, 0.25, 0.5, 0.5), scored("chair", 0.0, 0.0, 0.0, 0.0, true)});
  ASSERT_EQ(table.categories.size(), 2u);
  EXPECT_EQ(table.categories[0].category, "chair");
  EXPECT_EQ(table.categories[0].pairs, 3u);
  EXPECT_EQ(table.categories[0].failed, 1u);
  EXPECT_DOUBLE_EQ(table.categories[0].fine.precision, 0.5);
  EXPECT_DOUBLE_EQ(table.categories[0].fine.recall, 0.25);
  EXPECT_DOUBLE_EQ(table.categories[0].coarse.precision, 0.5);
  EXPECT_EQ(table.categories[1].category, "table");
  EXPECT_DOUBLE_EQ(table.categories[1].fine.precision, 0.2);
  EXPECT_EQ(table.mean.category, "mean");
  EXPECT_EQ(table.mean.pairs, 4u);
  EXPECT_EQ(table.mean.failed, 1u);
  EXPECT_DOUBLE_EQ(table.mean.fine.precision, 0.35);  // (0.5 + 0.2) / 2: categories weigh equally
  EXPECT_DOUBLE_EQ(table.mean.coarse.recall, 0.45);
  const auto empty = tabulate({});
  EXPECT_TRUE(empty.categories.empty());
  EXPECT_EQ(empty.mean.pairs, 0u);
}

}  // namespace
}  // namespace topomorph
