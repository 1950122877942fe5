// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: hand-built source / target pairs for blending, each with its correspondence.
#pragma once

#include <string>

#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"

namespace topomorph::testing {

/// A source, a target and the correspondence between them.
struct BlendPair {
  StructureGraph source;
  StructureGraph target;
  Correspondence correspondence;
};

/// The match of parts named on each side (origin Given).
[[nodiscard]] PartMatch named_match(const StructureGraph& source, const StructureGraph& target, const std::vector<std::string>& s,
                                    const std::vector<std::string>& t, SplitForm split = SplitForm::None,
                                    std::vector<std::uint16_t> pieces = {});

/// Every part of `source` matched to the part of `target` with the same name, when there is one.
[[nodiscard]] Correspondence match_by_name(const StructureGraph& source, const StructureGraph& target);

/// A four-legged table (top sheet, legs in a rotation group); `stretcher` adds a bar between the
/// front two legs at mid height; `leg_height` sets the legs (and the top's height).
[[nodiscard]] StructureGraph fixture_table(const std::string& name, bool stretcher, double leg_height = 0.75,
                                           double top_width = 1.2);

/// Grow: the plain table → the table with a stretcher (the stretcher is unmatched in the target).
[[nodiscard]] BlendPair grow_pair();
/// Shrink: the reverse of grow_pair().
[[nodiscard]] BlendPair shrink_pair();

/// A seat sheet, two back posts (a reflection group) on it, and either one back panel (sheet) across
/// the posts or `bars` horizontal bars (curves, a translation group) between them; `rail` adds a top
/// rail joining the posts.
[[nodiscard]] StructureGraph fixture_back(const std::string& name, int bars, bool rail = false);

/// Split by cloning: the panel back → three bars (a file's 1 → 3, SplitForm::None).
[[nodiscard]] BlendPair split_clone_pair();
/// Split by cutting: one long bar across the posts → two bars, each half of it (SplitForm::Cut).
[[nodiscard]] StructureGraph fixture_cut_source();
[[nodiscard]] StructureGraph fixture_cut_target();
[[nodiscard]] BlendPair split_cut_pair();
/// Merge: a table with a front and a back stretcher → one middle stretcher (2 → 1).
[[nodiscard]] BlendPair merge_pair();
/// Grow with two contacts on a reflection group: the posts without, then with, a top rail (the seed
/// is the central joint on the seat, thesis Fig. 4.5b).
[[nodiscard]] BlendPair rail_pair();

/// Symmetric Hausdorff distance of two parts' dense samples (33 per curve, 9 × 9 per sheet), metres.
[[nodiscard]] double part_distance(const Part& a, const Part& b);

/// The largest part_distance between each part of `blended` and its counterpart in `reference`
/// (`counterpart[i]`: the reference part of blended part i); +inf when the part counts differ.
[[nodiscard]] double worst_part_distance(const StructureGraph& blended, const StructureGraph& reference,
                                         const std::vector<PartId>& counterpart);

}  // namespace topomorph::testing
