// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: part colours — distinct, deterministic, and shared by the two sides of a match.
#pragma once

#include <cstddef>
#include <vector>

#include "core/common/ids.h"
#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"
#include "core/render/draw_list.h"

namespace topomorph {

/// The grey of parts a correspondence leaves unmatched (never produced by palette_colour).
inline constexpr Rgb kUnmatchedGrey{0.70, 0.70, 0.70};

/// Colour number `index` of the part palette: hues step by the golden angle (so any run of
/// consecutive colours is spread around the hue circle) in three saturation / value bands, so
/// colours k and k + 1 always differ in hue by about 137° and never come near grey or white.
/// Deterministic: depends on `index` only.
[[nodiscard]] Rgb palette_colour(std::size_t index);

/// One colour per part, palette_colour(part index).
[[nodiscard]] IdVector<PartId, Rgb> part_colours(const StructureGraph& graph);

/// The colours of a correspondence picture.
struct CorrespondenceColours {
  IdVector<PartId, Rgb> source;  ///< per source part
  IdVector<PartId, Rgb> target;  ///< per target part
  /// The matches after join_shared_parts() (each part in at most one), in its order; match k is
  /// drawn in palette_colour(k) on both sides, so split and merge members share one colour.
  std::vector<PartMatch> matches{};
};

/// Colours for a correspondence between `source` and `target`: parts of match k get
/// palette_colour(k), parts no match names get kUnmatchedGrey.
/// \throw NotFound naming the side and the id when a match names a part the graph lacks
[[nodiscard]] CorrespondenceColours correspondence_colours(const Correspondence& correspondence, const StructureGraph& source,
                                                           const StructureGraph& target);

/// A perceptually ordered ramp for matrices (dark blue → teal → yellow): t in [0, 1], clamped.
[[nodiscard]] Rgb ramp_colour(double t);

}  // namespace topomorph
