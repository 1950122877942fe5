// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: reported matches of matched repeated arrays (ReportingOptions::expand_repeated_groups):
// member ↔ member by position where positions tell the members apart, all × all where they do not.
#pragma once

#include <optional>
#include <vector>

#include "core/geotopo/deformed_shape.h"
#include "core/geotopo/shape_samples.h"
#include "core/graph/correspondence.h"

namespace topomorph {

/// Whether a search group is an array of interchangeable members: a translational array, a
/// rotational one of ≥ 5, or a rotational fan of curves running across the axis and away from it
/// (spokes, the feet of a swivel base) whatever its count. Not four legs parallel to the axis
/// (each at its own corner) nor four aprons or stretchers running around it (each one side).
[[nodiscard]] bool is_repeated_group(const SearchGroup& group, const ShapeSamples& shape);

/// For each member of `source_group` (in member order), the index in `target_group.members` of the
/// member its position pairs it with, when positions tell the members apart; nullopt when they do
/// not. Positions are the member centres in the searched frames (unit height, bottom centre at the
/// origin, any turn applied), not stretched to a common box. They tell the members apart when both
/// groups have the same count (≥ 2) and every source member lies within `tolerance` × the member
/// spacing (the smallest distance between two members of either group) of a target member: with
/// `tolerance` < 1/2 (clamped to 0.49) that nearest member is unique and the pairing one-to-one — a
/// shape against its copy, turned or with millimetre noise. Arrays of other counts (five slats
/// against three) or other sizes (the bars of a wider bed) are not told apart: their members are
/// interchangeable, as the benchmark's labels have them. `tolerance` ≤ 0: never.
[[nodiscard]] std::optional<std::vector<std::size_t>> pair_members_by_position(const SearchGroup& source_group,
                                                                               const ShapeSamples& source,
                                                                               const SearchGroup& target_group,
                                                                               const ShapeSamples& target, double tolerance);

/// The expansion matches of a search's answer `c` (origin Expansion, one per source member, pairs
/// the answer does not already hold): for every source group the search assigned to a target group
/// where both are repeated arrays (is_repeated_group), each member pairs with its positional
/// counterpart (pair_members_by_position with `position_tolerance`) or, when positions do not tell
/// the members apart, with every target member. `source`/`target` are the searched shapes; with
/// `reversed` the matches read input source → input target (the searched target is the input
/// source). Unsorted and unmerged.
[[nodiscard]] std::vector<PartMatch> expansion_matches(const ShapeSamples& source, const ShapeSamples& target,
                                                       const DeformedShape& state, const Correspondence& c, bool reversed,
                                                       double position_tolerance);

}  // namespace topomorph
