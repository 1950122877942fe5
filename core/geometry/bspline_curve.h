// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: clamped cubic B-spline curves (thesis §4.4.1: parts abstracted as curves).
#pragma once

#include <vector>

#include "core/common/math.h"

namespace topomorph {

/// Orthonormal frame at a curve point (Frenet where defined, a stable fallback where straight).
struct CurveFrame {
  Vec3 tangent;
  Vec3 normal;
  Vec3 binormal;
};

/// A clamped uniform B-spline curve, cubic with >= 4 control points, lower degree below that.
/// Parameter u in [0,1] (not arc length). Control points are in metres.
class BSplineCurve {
 public:
  BSplineCurve() = default;
  /// \pre !controls.empty()  (checked: throws InvalidInput)
  explicit BSplineCurve(std::vector<Vec3> controls);

  [[nodiscard]] const std::vector<Vec3>& controls() const { return controls_; }
  /// Mutable control points: deformation rewrites them in place; the count must stay the same.
  [[nodiscard]] std::vector<Vec3>& controls() { return controls_; }
  [[nodiscard]] std::size_t control_count() const { return controls_.size(); }
  [[nodiscard]] int degree() const;

  /// Point at parameter u (clamped to [0,1]).
  [[nodiscard]] Vec3 point(double u) const;
  /// First derivative dC/du.
  [[nodiscard]] Vec3 derivative(double u) const;
  /// Tangent / normal / binormal; the normal follows curvature (numerical second derivative) and
  /// falls back to a fixed direction perpendicular to the tangent on straight stretches.
  [[nodiscard]] CurveFrame frame(double u) const;
  /// count points at u = i/(count-1) (count >= 2), or the midpoint for count == 1.
  [[nodiscard]] std::vector<Vec3> sample(std::size_t count) const;
  /// Arc length by adaptive polyline refinement (relative accuracy ~1e-9 on smooth curves).
  [[nodiscard]] double length() const;
  /// Parameter of the point on the curve closest to p (global sampling, then Newton refinement).
  [[nodiscard]] double closest_parameter(const Vec3& p) const;
  [[nodiscard]] Box3 bounding_box() const;  ///< box of the control polygon (contains the curve)
  /// Applies an affine map to the control points (B-splines are affinely invariant).
  void transform(const Affine3& map);

  bool operator==(const BSplineCurve&) const = default;

 private:
  std::vector<Vec3> controls_;
};

}  // namespace topomorph
