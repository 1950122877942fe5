// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: user-controlled part blending (thesis §5.1.1): blend only selected source parts and their
// symmetry partners toward their matches; the rest stays the source's.
#pragma once

#include <span>

#include "core/blend/blend_order.h"
#include "core/blend/inbetween.h"

namespace topomorph {

/// The order running, in one slot over [0, 1], every op holding a node of a selected source part
/// (a part's op carries its symmetry partners, split pieces or merge siblings); unmatched selected
/// parts shrink. Grows are never selected (the thesis' tool does not grow parts). Other ops stay in
/// their source state.
/// \throw NotFound naming a part id the source lacks.
[[nodiscard]] BlendOrder part_blend_order(const BlendPlan& plan, std::span<const PartId> source_parts);

/// The source with the selected parts blended to ratio t ∈ [0, 1]: the parts outside the selection keep
/// their source geometry and place exactly, and the selected ones are relinked to them
/// (BlendAnchor::Pinned). t = 0 is the source.
/// \throw NotFound for an unknown part; InvalidInput for t outside [0, 1].
[[nodiscard]] InBetween blend_parts(const BlendPlan& plan, std::span<const PartId> source_parts, double t);

}  // namespace topomorph
