// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: recursive blending (thesis §4.5): an in-between as the source or target of a new blend,
// its correspondence to the inputs inferred by composition.
#pragma once

#include "core/blend/blend_plan.h"
#include "core/blend/inbetween.h"
#include "core/graph/correspondence.h"

namespace topomorph {

/// The correspondence from an in-between's graph to the plan's source: every part of the in-between
/// matches the source parts its node stands for (a split piece its split source, several pieces of one
/// split a merge k → 1; a merge target the merge's source parts, 1 → k; a grown part nothing).
/// Matches are joined so each part appears once (join_shared_parts); origin Given (inferred, not
/// searched).
[[nodiscard]] Correspondence correspondence_to_source(const BlendPlan& plan, const InBetween& inbetween);

/// The same to the plan's target input (a split source its pieces' target parts, 1 → m; merge pieces
/// their target; a shrinking part nothing).
[[nodiscard]] Correspondence correspondence_to_target(const BlendPlan& plan, const InBetween& inbetween);

/// Composition by transitivity (thesis §4.5): a ↔ c whenever a ↔ b and b ↔ c for some b; matches
/// rebuilt per source part and joined so each part appears once. E.g. {a↔b1, a↔b2, c↔b1, d↔b2}
/// (a → b, then b → {c, d} reversed) gives a ↔ {c, d}.
[[nodiscard]] Correspondence compose(const Correspondence& a_to_b, const Correspondence& b_to_c);

/// The reverse correspondence (source and target sides swapped).
[[nodiscard]] Correspondence reversed(const Correspondence& c);

}  // namespace topomorph
