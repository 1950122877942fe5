// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a clamped bicubic B-spline sheet fitted over a part's mid-surface (thesis §4.4.1: "a
// quadrilateral patch that best fits the boundary ... for a bi-cubic B-spline fitting").
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/geometry/bspline_sheet.h"

namespace topomorph {

struct FitSheetOptions {
  std::size_t min_controls = 4;  ///< per direction (the authors' sheets are 4×4 to 8×8), ≥ 4
  std::size_t max_controls = 8;  ///< per direction, ≥ min_controls
  /// Target distance between controls, metres: a side of length L gets round(L / spacing) controls
  /// within [min, max]; ≤ 0 gives min_controls.
  double control_spacing = 0.0;
  /// Weight of the second-difference penalty (along u and along v) relative to the data term.
  double smoothing = 1e-3;
  /// When the outline's box in the principal frame is more than this factor larger than the
  /// smallest box over in-plane rotations (0.5° steps), the smallest box's frame is used instead:
  /// the principal axes of a round or square plate are arbitrary, its smallest box is not (a
  /// rounded square top gets its sides as u and v, as its generator or modeller laid it out).
  /// ≤ 0 keeps the principal frame always.
  double frame_box_slack = 1.01;
  /// Which in-plane axis is u. Longest: the longer one. Upright (inputs z up): on a sheet tilted
  /// more than ~25° from horizontal (|normal · z| < upright_normal_z) v is the axis that climbs
  /// most and u runs across; on a near-horizontal sheet u is the axis closest to x. Measured with
  /// `bench ingest --sheet-frame`: Upright leaves the GeoTopo loss of generated tables unchanged
  /// (seeds 2026, 7, 11), so the default stays Longest.
  enum class Frame { Longest, Upright } frame = Frame::Longest;
  double upright_normal_z = 0.9;
  /// Signs relative to the shape (inputs z up): when set, an in-plane axis within 45° of horizontal
  /// points away from this point (the shape's box centre, metres) where the samples' centroid lies
  /// more than `outward_min` (metres) from it along the axis' horizontal part; nearer, or a steeper
  /// axis, keeps the world sign. The shape's half turn about z then turns these axes with it (a
  /// wing's span runs root to tip on both sides, a seat's depth points to the front whichever way
  /// the chair faces), while a part centred on the shape (a table top) keeps the world sign, since
  /// its turn cannot be seen. Unset: world signs only.
  std::optional<Vec3> outward_from = std::nullopt;
  double outward_min = 0.0;
};

/// Fits a sheet to the surface samples of a plate-like part (N × 3, metres; both faces sampled
/// alike, e.g. vertices plus area-proportional samples). The principal plane of the samples is the
/// parameter plane, its axes the principal ones (or the sides of the outline's smallest box, see
/// frame_box_slack), u and v assigned by `frame`, each pointing along its largest world component's
/// positive direction, or away from the shape (`outward_from`). A modeller's sheet (the authors'
/// XML, the generator's) keeps its own u and v through a half turn of the shape; a plate symmetric
/// under that turn and centred on the shape (a table top) is the same surface turned, so no
/// geometry-only rule can follow it there, and its directions stay world-fixed. A quadrilateral is
/// fitted to the outline (the samples extreme along the four diagonals of the outline's box), each
/// sample gets (u, v) by inverting the quad's bilinear map (samples up to 0.3 outside are clamped
/// onto its border, so rounded outlines bulge the border; farther ones are dropped), and the controls
/// minimise Σ |S(u_k, v_k) − p_k|² + λ·(second differences): with both faces sampled equally the
/// least-squares surface is their middle, the mid-surface. Controls are u-major (as the XML).
/// Works for sheets that are height fields over their principal plane (bent less than ~90°).
/// \pre samples has ≥ 4 finite points spanning a plane (throws InvalidInput).
[[nodiscard]] BSplineSheet fit_sheet(const std::vector<Vec3>& samples, const FitSheetOptions& options = {});

}  // namespace topomorph
