// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one in-between of a blend.
#include "core/blend/inbetween.h"

#include "core/blend/blend_evaluator.h"

namespace topomorph {

InBetween evaluate_inbetween(const BlendPlan& plan, const BlendOrder& order, double t, BlendAnchor anchor) {
  detail::BlendEvaluator evaluator(plan, order, anchor);
  evaluator.evaluate(t);
  return evaluator.emit(evaluator.score());
}

StructureGraph blend_at(const BlendPlan& plan, const BlendOrder& order, double t) {
  return evaluate_inbetween(plan, order, t).graph;
}

PlausibilityScores score_inbetween(const BlendPlan& plan, const InBetween& inbetween) {
  detail::BlendEvaluator evaluator(plan, BlendOrder{}, BlendAnchor::Floor);
  evaluator.load(inbetween);
  return evaluator.score();
}

}  // namespace topomorph
