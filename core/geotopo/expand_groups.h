// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: reported matches of matched repeated arrays (ReportingOptions::expand_repeated_groups):
// member ↔ member by position where positions tell the members apart, all × all where they do not.
#pragma once

#include <optional>
#include <utility>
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

/// The array guard (ReportingOptions::lone_part_array_reach): the (searched source part, searched
/// target part) pairs to leave out of the report where a single part (a group of one) and a
/// repeated array (is_repeated_group) were matched, the part paired with several members (a lone
/// stretcher cloned onto a swivel base's feet, or the feet merged onto it), although it lies far
/// from every one of them: the centre of the member nearest it (centres in the searched frames, as
/// pair_members_by_position) is farther than `reach` × the larger control-box diagonal of the two.
/// Such a part has no counterpart in the array; reported, it reads as one wrong pair per member. A
/// single part lying on the array (one slat against three) keeps all its pairs: array members are
/// interchangeable. Groups of two or more against an array are left alone (two trestle feet over a
/// star of four lie as far from the star's feet as the stretcher does, yet are feet), and arrays
/// matched onto arrays are expansion_matches' concern. `reach` ≤ 0: nothing. Sorted.
[[nodiscard]] std::vector<std::pair<PartId, PartId>> lone_part_array_pairs(const ShapeSamples& source, const ShapeSamples& target,
                                                                           const DeformedShape& state, double reach);

}  // namespace topomorph
