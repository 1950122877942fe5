// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: symmetry groups found from the parts (thesis §4.4.1: "grouping relations among
// reflectional and rotationally symmetric parts are detected as in Wang et al. [56] (without
// hierarchy construction)").
#pragma once

#include <vector>

#include "core/common/ids.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

struct DetectGroupsOptions {
  /// Two parts are congruent candidates when their principal extents and areas differ by at most
  /// this fraction (plus the matching tolerance for thin extents).
  double size_tolerance = 0.1;
  /// A transform maps one part onto another when the mean distance from the moved samples to the
  /// other's surface (both ways) is at most this fraction of the shape's diagonal.
  double match_tolerance = 0.01;
  /// Angle tolerance for equal angular steps of a rotation group, degrees.
  double angle_tolerance_deg = 2.0;
  /// Relative tolerance for equal radii (rotation) and equal steps (translation).
  double spacing_tolerance = 0.08;
  std::size_t match_samples = 64;  ///< samples per part in the matching test
  /// Leave out a mirror pair off the shape's mirror plane (the plane most shared among the pairs
  /// that repeated structures leave free) when each member mirrors onto itself across a parallel
  /// plane through its centre and spans along the normal at least half the members' separation
  /// (two equal wheels one behind the other: a translated copy as much as a mirrored one).
  bool drop_translated_pairs = true;
};

/// Symmetry groups of a shape's parts, each with its kind and generator from detect_symmetry()
/// (core/graph). Congruent parts (same kind, extents and area) are grouped, largest structures
/// first: a set of ≥ 3 congruent parts — all of one congruence class, or those of it that touch one
/// common part — whose centres are evenly spaced on a circle and whose members the rotation by
/// 2π/n maps onto each other is a rotation group (star feet, spokes, a square table's legs); one
/// whose centres are evenly spaced on a line with translated copies is a translation group (bars,
/// slats). The remaining congruent parts pair up as reflections: every pair that a mirror plane
/// maps onto each other is a candidate, and pairs on the plane that most candidates share (the
/// shape's own mirror plane; on a tie, the plane across x, the left-right axis of the authors' data
/// and of the benchmark) are taken first,
/// then the best-matching others; a pair whose plane no other candidate shares is left out when
/// some plane is shared (a coincidence, not a symmetry of the shape). Off the shape's mirror plane, a pair of parts
/// that each mirror onto themselves across a parallel plane and span it widely (two equal wheels one
/// behind the other: as much a translation as a reflection) is left out
/// (DetectGroupsOptions::drop_translated_pairs). A row counts as a translation group only when that mirror
/// plane maps it onto itself (bars across a chair's back), so rows beside the plane pair up across it. Members are ordered by
/// angle (rotation), along the line (translation), or by id; groups by their first member. \param graph    parts with
/// abstractions and meshes, contacts already detected \param samples  per part, points on its surface, metres \param diagonal the
/// shape's bounding-box diagonal, metres (> 0)
[[nodiscard]] std::vector<SymmetryGroup> detect_groups(const StructureGraph& graph,
                                                       const IdVector<PartId, std::vector<Vec3>>& samples, double diagonal,
                                                       const DetectGroupsOptions& options = {});

}  // namespace topomorph
