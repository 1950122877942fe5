// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the common frame a pair is blended in (thesis §4.4.2: inputs upright, aligned before
// part correspondence).
#pragma once

#include "core/common/math.h"
#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

/// The map of the target into the source's frame: a quarter turn about the up axis z through the
/// target's bounding-box bottom centre, then the translation of that point onto the source's.
struct BlendFrame {
  Affine3 target_to_source = Affine3::Identity();
  int quarter_turns = 0;  ///< 0..3, counter-clockwise seen from +z
};

/// The turn (0°, 90°, 180° or 270° about z; the generated benchmark turns shapes by 180°, GeoTopo tries
/// 180° and 90°) under which the matched parts' centres are closest (mean squared distance over every
/// (source, target) pair the correspondence implies), with bottom centres put together. With
/// `search_turns` off, or no matches, no turn is applied (only the translation).
/// \pre both graphs have parts.
[[nodiscard]] BlendFrame align_target_frame(const StructureGraph& source, const StructureGraph& target,
                                            const Correspondence& correspondence, bool search_turns = true);

}  // namespace topomorph
