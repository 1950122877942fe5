// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one-to-many matches for target parts a search left unmatched (coverage completion).
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "core/geotopo/shape_samples.h"

namespace topomorph {

/// For each target part in `unmatched`, the source part that covers it, if one does.
///
/// The group-level search is one-to-one, so a source part standing for several target groups (a
/// headboard panel for the target's posts, rail and bars; a disc wheel for rim, hub and spokes)
/// reaches only one of them, and the others are left unmatched although they lie on it. Each shape
/// is stretched onto the other's box (so proportions — a wider bed, a taller back — do not count);
/// a target part is covered by the source part nearest to its samples when the mean distance of
/// those samples to that part's abstraction is at most `max_distance` and none is farther than
/// 2.5 × `max_distance` (unit-height units of the source). A part the source lacks (a footboard)
/// stays unmatched: it lies away from every source part.
///
/// \return (source part, target part) pairs in the searched direction, ascending by target part.
[[nodiscard]] std::vector<std::pair<PartId, PartId>> cover_unmatched_targets(const ShapeSamples& source,
                                                                             const ShapeSamples& target,
                                                                             std::span<const PartId> unmatched,
                                                                             double max_distance);

}  // namespace topomorph
