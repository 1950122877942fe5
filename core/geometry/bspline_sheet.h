// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: tensor-product clamped bicubic B-spline sheets (thesis §4.4.1: parts as sheets).
#pragma once

#include <vector>

#include "core/common/math.h"

namespace topomorph {

/// Tangents and unit normal at a sheet point.
struct SheetFrame {
  Vec3 du;      ///< ∂S/∂u
  Vec3 dv;      ///< ∂S/∂v
  Vec3 normal;  ///< unit (du × dv), or a fallback perpendicular where the sheet is degenerate
};

/// A tensor-product clamped uniform B-spline sheet over (u,v) in [0,1]², cubic in each direction
/// with >= 4 controls, lower degree below that. Controls are u-major, as in the original XML:
/// control(i, j) = controls[i * count_v + j], i < count_u, j < count_v. Metres.
class BSplineSheet {
 public:
  BSplineSheet() = default;
  /// \pre count_u, count_v >= 1 and controls.size() == count_u * count_v (throws InvalidInput)
  BSplineSheet(std::size_t count_u, std::size_t count_v, std::vector<Vec3> controls);

  [[nodiscard]] std::size_t count_u() const { return count_u_; }
  [[nodiscard]] std::size_t count_v() const { return count_v_; }
  [[nodiscard]] std::size_t control_count() const { return controls_.size(); }
  [[nodiscard]] const std::vector<Vec3>& controls() const { return controls_; }
  /// Mutable control points: deformation rewrites them in place; the grid size stays the same.
  [[nodiscard]] std::vector<Vec3>& controls() { return controls_; }
  [[nodiscard]] const Vec3& control(std::size_t i, std::size_t j) const { return controls_[i * count_v_ + j]; }

  [[nodiscard]] Vec3 point(double u, double v) const;
  [[nodiscard]] SheetFrame frame(double u, double v) const;
  /// e × e points at (i/(e-1), j/(e-1)), u-major (e >= 2), or the centre for e == 1.
  [[nodiscard]] std::vector<Vec3> sample(std::size_t e) const;
  /// Surface area by Gauss-Legendre quadrature over the knot spans.
  [[nodiscard]] double area() const;
  /// (u, v) of the closest point to p (grid search, then bounded projected Newton steps).
  [[nodiscard]] Vec2 closest_parameter(const Vec3& p) const;
  [[nodiscard]] Box3 bounding_box() const;  ///< box of the control grid (contains the sheet)
  void transform(const Affine3& map);

  bool operator==(const BSplineSheet&) const = default;

 private:
  std::size_t count_u_ = 0;
  std::size_t count_v_ = 0;
  std::vector<Vec3> controls_;
};

}  // namespace topomorph
