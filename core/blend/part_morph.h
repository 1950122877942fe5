// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: geometric morphs of one aligned part pair (thesis §4.4.5 "Geometric morph";
// ALGORITHM-NOTES "Morph is not plain control-point lerp"), and the two-handle fit of relinking.
#pragma once

#include <span>
#include <variant>
#include <vector>

#include "core/blend/part_alignment.h"

namespace topomorph {

/// A curve pair encoded relative to two anchor points (the ends, or an end and the middle for a
/// curve whose ends nearly meet). At t the anchors are interpolated linearly; each curve is decoded
/// on the interpolated anchors by the similarity that takes its own anchor segment onto them
/// (minimal rotation, length ratio), and the two decodings are blended with weights 1 − t and t.
/// Exact at t = 0 and t = 1. Degenerate anchors (a curve shorter than 1e-9 m end to end) fall back
/// to linear interpolation of the controls.
struct CurveMorph {
  PartCoord anchor_a{0.0, 0.0}, anchor_b{1.0, 0.0};
  Vec3 source_a = Vec3::Zero(), source_b = Vec3::Zero();
  Vec3 target_a = Vec3::Zero(), target_b = Vec3::Zero();
  std::vector<Vec3> source_local, target_local;  ///< controls minus their anchor a, n × 3
  bool linear = false;
};

/// A sheet pair encoded in frames: centre (control centroid) and orientation (Gram-Schmidt of the
/// mean u and v control steps). At t the centres are interpolated linearly and the orientations by
/// slerp; both local shapes are blended and placed in the interpolated frame. Exact at t = 0 and 1.
struct SheetMorph {
  Vec3 source_centre = Vec3::Zero(), target_centre = Vec3::Zero();
  Eigen::Quaterniond source_rotation = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond target_rotation = Eigen::Quaterniond::Identity();
  std::vector<Vec3> source_local, target_local;  ///< controls in their frame, n × 3
};

using PartMorph = std::variant<CurveMorph, SheetMorph>;

/// Encodes an aligned pair once (plan time).
[[nodiscard]] PartMorph encode_morph(const AlignedPartPair& pair);

/// Controls of the morph at t ∈ [0, 1], written to `out` (size = the pair's control count).
void morph_controls(const PartMorph& morph, double t, std::span<Vec3> out);

/// Controls folded towards point p: p + s·(c − p) for each control c (s = 0: collapsed on p).
void fold_controls(std::span<const Vec3> controls, const Vec3& p, double s, std::span<Vec3> out);

/// The similarity x ↦ q1 + s·R·(x − p1) taking the handle segment p1 → p2 onto q1 → q2 (R minimal
/// rotation, s the length ratio), applied to `controls` in place. When the scale falls outside
/// [min_scale, max_scale], or either segment is shorter than 1e-9 m, the controls are translated by
/// the mean handle displacement instead and false is returned.
bool two_handle_fit(std::span<Vec3> controls, const Vec3& p1, const Vec3& p2, const Vec3& q1, const Vec3& q2, double min_scale,
                    double max_scale);

/// The minimal rotation taking unit vector a onto unit vector b (a fixed perpendicular axis for
/// opposite vectors).
[[nodiscard]] Mat3 minimal_rotation(const Vec3& a, const Vec3& b);

}  // namespace topomorph
