// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the global reflection symmetry of an upright shape — the best mirror plane parallel to
// the up axis (z), as the thesis detects it (§4.5, "Global reflectional symmetry").
#pragma once

#include <cstddef>
#include <span>

#include "core/common/math.h"

namespace topomorph {

struct VerticalReflectionOptions {
  /// Coarse search: plane normals every 180° / angle_steps; the best local minima are refined.
  std::size_t angle_steps = 90;
  /// A set is symmetric when its deviation is below this fraction of its bounding-box diagonal
  /// (thesis §4.5: 0.05 ℓ).
  double symmetric_deviation = 0.05;
  /// Planes whose deviation is within this fraction of the diagonal of the best one are ties; of
  /// those, the one needing the least turn about z to face ±x wins, so inputs that come in a
  /// canonical pose (square tables, which have several mirror planes) are not turned.
  double tie_tolerance = 0.01;
};

/// The chosen mirror plane and how well the set matches its mirror image.
struct VerticalReflection {
  Vec3 point = Vec3::Zero();        ///< on the plane: the centroid of the points (metres)
  Vec3 normal = Vec3::UnitX();      ///< unit and horizontal: (cos angle, sin angle, 0)
  double angle = 0.0;               ///< of the normal from +x about z, radians in [0, π)
  double deviation = 0.0;           ///< Hausdorff distance between the points and their mirror image (metres)
  double relative_deviation = 0.0;  ///< deviation / bounding-box diagonal (0 for a point-like set)
  bool is_symmetric = true;         ///< relative_deviation < options.symmetric_deviation
};

/// Finds the vertical plane that best mirrors `points` onto themselves.
/// \param points  n × 3, metres, z up; any n (an empty or point-like set is symmetric about x = 0).
/// Deterministic. \throw InvalidInput when a point is not finite or angle_steps < 4.
[[nodiscard]] VerticalReflection detect_vertical_reflection(std::span<const Vec3> points,
                                                            const VerticalReflectionOptions& options = {});

/// `p` mirrored in the plane through `point` with unit `normal`.
[[nodiscard]] inline Vec3 reflect(const Vec3& p, const Vec3& point, const Vec3& normal) {
  return p - 2.0 * (p - point).dot(normal) * normal;
}

}  // namespace topomorph
