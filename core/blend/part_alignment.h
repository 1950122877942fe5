// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: point correspondence inside matched parts (thesis §4.4.2 "Curve and sheet correspondence";
// the code's equalizeSuperNodeResolutions / equalizeSuperNodeTypes).
#pragma once

#include <cstddef>

#include "core/graph/contact.h"
#include "core/graph/part.h"

namespace topomorph {

/// How a coordinate on an input part maps into the common parametrisation of a blend node. Applied
/// in this order: sheet → curve conversion (the iso-line along u at v = across, or along v at
/// u = across), then for curves the sub-range [u0, u1] ↦ [0, 1] (cut pieces) and the reversal, for
/// sheets the transpose and the two reversals (the 8 symmetries of the parameter square).
struct CoordMap {
  bool sheet_to_curve = false;
  bool along_u = true;  ///< sheet_to_curve: the iso-line runs along u (else along v)
  double across = 0.5;  ///< sheet_to_curve: the fixed other parameter of the iso-line
  double u0 = 0.0;      ///< curves: the input range mapped onto [0, 1]
  double u1 = 1.0;
  bool swap_uv = false;  ///< sheets: (u, v) ↦ (v, u) first
  bool flip_u = false;   ///< u ↦ 1 − u (curves and sheets)
  bool flip_v = false;   ///< v ↦ 1 − v (sheets)

  /// Input coordinate → common coordinate (clamped to [0, 1]²; a curve's v is 0).
  [[nodiscard]] PartCoord to_common(PartCoord c, bool input_is_curve) const;
  /// Common coordinate → input coordinate (the inverse of to_common on its image).
  [[nodiscard]] PartCoord to_input(PartCoord c, bool input_is_curve) const;
  bool operator==(const CoordMap&) const = default;
};

/// Two matched parts in one parametrisation: the same kind (curve or sheet) and the same control
/// count (grid), so that control i of `source` corresponds to control i of `target`. This is what
/// the morph interpolates and what surface reconstruction encodes (source and target geometry in a
/// common parametrisation). Coordinates of input contacts reach it through the maps.
struct AlignedPartPair {
  PartGeometry source;
  PartGeometry target;
  CoordMap source_map;  ///< input source part → common (never reverses: the source sets the direction)
  CoordMap target_map;  ///< input target part → common
  /// Mean distance (metres) between corresponding uniform samples of the two, after alignment.
  double mean_distance = 0.0;
};

/// A sub-range of a source curve: piece `index` of `count` equal parameter ranges (SplitForm::Cut).
struct CurvePiece {
  std::size_t index = 0;
  std::size_t count = 1;
};

/// Aligns a matched pair (thesis §4.4.2), both in one frame (the target already mapped into the
/// blend frame): curve ↔ curve by end matching, reversing the target when its ends pair crosswise
/// (compared with the centres removed, so a translated part still pairs by direction); sheet ↔ sheet
/// by the best of the 8 corner pairings (transpose, u and v reversal) by corner distance with the
/// centres removed; sheet ↔ curve by replacing the sheet with its iso-line (along u or v, across
/// value in {0, 1/8, …, 1}) closest to the curve in mean squared sample distance. Both sides are then
/// refitted by least squares to one control count: max(source, target, 4) per direction (a curve
/// made from a sheet counts the sheet's controls along the iso-line). `piece` restricts the source
/// curve to one equal-length piece (ignored for a sheet source).
/// Cost: O(controls²) for the refits; a plan-time operation.
[[nodiscard]] AlignedPartPair align_parts(const Part& source, const Part& target, CurvePiece piece = {});

/// The geometry `g` (curve or sheet) rebuilt from `controls` with g's grid.
[[nodiscard]] PartGeometry with_controls(const PartGeometry& g, std::vector<Vec3> controls);

}  // namespace topomorph
