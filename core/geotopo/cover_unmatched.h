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

/// Reflection completion of unmatched target parts (issue 15 class 3; the thesis' split of one
/// part onto a reflection pair): a single part lying on its shape's global mirror plane stands for
/// both members of the other shape's left / right pair (one tail fin for a V-tail's two, one rear
/// wheel for a tricycle's two), yet the one-to-one group search often spends the pair on another
/// pair (the V-tail on the stabilizers) or the single part elsewhere, and the part or the pair is
/// left out. Both shapes must have the same clear global mirror plane (ShapeSamples::mirror_axis).
/// Each shape is stretched onto the other's box, then the pair is folded onto the mirror plane
/// (every point's coordinate across the plane set to the plane's):
///  - an unmatched target part of a two-member reflection group is matched to the single source
///    part (a group of its own, centred on the plane) that covers its folded samples;
///  - an unmatched single target part centred on the plane is matched to both members of the
///    source reflection pair whose folded member covers its samples.
/// Pairs count only when each member reaches no farther across the plane than along it (wheels,
/// fins; a wing or stabilizer would fold into a line lying on the fuselage). "Covers" is the test
/// of cover_unmatched_targets with `max_distance`.
/// \return (source part, target part) pairs in the searched direction, ascending, unique.
[[nodiscard]] std::vector<std::pair<PartId, PartId>> cover_unmatched_by_reflection(const ShapeSamples& source,
                                                                                   const ShapeSamples& target,
                                                                                   std::span<const PartId> unmatched,
                                                                                   double max_distance);

/// Matches across the mirror plane that fold a flat pair (issue 15 class 4, airplanes): of `pairs`
/// (source part, target part), those that match a member of one shape's flat left / right pair —
/// a two-member reflection group centred on the mirror plane whose members each reach farther
/// across the plane than along it (stabilizers, wings) — onto a single part of the other shape
/// centred on that plane whose reach across it is under half the pair's span (each relative to its
/// shape's extent across the plane): a tail fin, a fuselage. Such a match turns a horizontal pair
/// into an upright part (a low tail's stabilizers onto a T-tail's fin, where the centre gate keeps
/// them from the T-tail's stabilizers); a one-piece stabilizer or wing spanning the pair's width
/// is not affected. Both shapes must have the same clear global mirror plane
/// (ShapeSamples::mirror_axis), else nothing is returned. \return a sorted subset of `pairs`.
[[nodiscard]] std::vector<std::pair<PartId, PartId>> flat_pair_folds(const ShapeSamples& source, const ShapeSamples& target,
                                                                     std::span<const std::pair<PartId, PartId>> pairs);

}  // namespace topomorph
