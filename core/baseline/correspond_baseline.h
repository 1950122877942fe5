// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the baseline part matcher — the simple greedy scheme of thesis §4.4.2, the reference
// row every better matcher must beat.
#pragma once

#include <cstddef>
#include <vector>

#include "core/baseline/vertical_reflection.h"
#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

/// Defaults are the thesis' (§4.4.2) where it gives one, else the authors' code
/// (ORIGINAL-CODE-FACTS §3.1, topo-blend's GraphCorresponder).
struct BaselineOptions {
  /// Greedy pairing stops when the smallest remaining cost exceeds this (thesis: 0.5 "throughout";
  /// the code used 0.4). Costs are part-to-part Hausdorff distances divided by the largest one.
  double similarity_threshold = 0.5;
  /// A chosen pair grows to 1→many (or many→1) with the other free parts whose cost is within
  /// this of the chosen cost, on whichever side has more of them (code: 0.04). 0 keeps it 1→1.
  double tolerance = 0.04;
  /// When either shape has fewer parts than this, the threshold is 1, so tiny shapes still match
  /// (code: 3; with max-normalized costs a 1×1 problem otherwise always costs exactly 1).
  std::size_t small_shape_parts = 3;
  /// Only curve↔curve and sheet↔sheet pairs (the code's rule). Off by default, as the thesis
  /// names no such rule and ground truth pairs sheets with curves (a back sheet with back bars).
  bool require_same_kind = false;
  /// Turn each shape about z so its global mirror plane (if it has one) is x = 0 (thesis §4.4.2).
  bool align_by_symmetry = true;
  /// Also try the source turned 180° about z and keep the turn whose shape-to-shape Hausdorff
  /// distance is smaller (thesis: "back and front distinguished by Hausdorff distance").
  bool choose_front_back = true;
  /// Parametric samples per direction of each part for the shape-level point clouds (mirror plane
  /// and front/back test): e per curve, e × e per sheet.
  std::size_t shape_samples = 6;
  VerticalReflectionOptions reflection{};
};

/// A shape brought into the baseline's frame, computed once and matched against many partners
/// (the all-pairs pattern: prepare n shapes, match n² pairs). Immutable; safe to share across threads.
struct BaselineShape {
  IdVector<PartId, std::vector<Vec3>> part_points;  ///< each part's control points in the frame (unit height)
  IdVector<PartId, PartKind> part_kinds;
  std::vector<Vec3> shape_points;          ///< samples of all parts in the frame
  VerticalReflection symmetry;             ///< the mirror plane found, in the unit-height frame before turning
  Affine3 to_frame = Affine3::Identity();  ///< input coordinates → frame
};

/// Normalizes `graph` to unit height (normalization_transform), turns its global mirror plane (if
/// it is symmetric) onto x = 0 by the smaller turn about z, and recentres its box over the origin.
/// \throw InvalidInput when the graph has no parts or a control point is not finite.
[[nodiscard]] BaselineShape prepare_baseline_shape(const StructureGraph& graph, const BaselineOptions& options = {});

struct BaselineResult {
  Correspondence correspondence;    ///< 1→1, 1→many and many→1 matches; parts named nowhere are unmatched
  std::vector<double> match_costs;  ///< per match, the normalized cost [0, 1] that selected it
  /// Mean normalized cost of the implied pairs, each unmatched part of either shape counting 1:
  /// in [0, 1], 0 for a shape matched with itself.
  double energy = 0.0;
  bool flipped = false;             ///< the source was turned 180° about z to face the target
  double alignment_distance = 0.0;  ///< Hausdorff distance between the aligned shapes (unit height)
};

/// Matches the parts of `source` to those of `target` (thesis §4.4.2): normalize by global scale,
/// align by global reflection symmetry with front and back told apart by Hausdorff distance, then
/// greedily pair the parts with the smallest Hausdorff distance between their control points while
/// it stays below the similarity threshold; the rest stays unmatched.
/// Deterministic: equal costs are taken in (source id, target id) order. Finite for single parts,
/// missing contacts and flat (zero-height) shapes.
/// \throw InvalidInput when a graph has no parts or a control point is not finite.
[[nodiscard]] BaselineResult correspond_baseline(const BaselineShape& source, const BaselineShape& target,
                                                 const BaselineOptions& options = {});

/// One-off form: prepares both shapes, then matches them.
[[nodiscard]] BaselineResult correspond_baseline(const StructureGraph& source, const StructureGraph& target,
                                                 const BaselineOptions& options = {});

}  // namespace topomorph
