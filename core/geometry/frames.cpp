// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: orthonormal frames.
#include "core/geometry/frames.h"

#include <cmath>

namespace topomorph {

Vec3 any_perpendicular(const Vec3& v) {
  const double n = v.norm();
  if (!(n > 0.0)) return Vec3::UnitX();
  const Vec3 u = v / n;
  // Cross with the coordinate axis least aligned with u, for good conditioning.
  const Vec3 axis = std::abs(u.x()) < 0.6 ? Vec3::UnitX() : (std::abs(u.y()) < 0.6 ? Vec3::UnitY() : Vec3::UnitZ());
  return u.cross(axis).normalized();
}

CurveFrame frame_from_tangent(const Vec3& tangent, const Vec3& bend) {
  CurveFrame f;
  const double tn = tangent.norm();
  f.tangent = tn > 0.0 ? Vec3(tangent / tn) : Vec3::UnitX();
  Vec3 n = bend - bend.dot(f.tangent) * f.tangent;
  if (n.norm() < 1e-9 * std::max(1.0, bend.norm())) n = any_perpendicular(f.tangent);
  f.normal = n.normalized();
  f.binormal = f.tangent.cross(f.normal);
  return f;
}

}  // namespace topomorph
