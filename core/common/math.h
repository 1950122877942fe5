// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the linear-algebra vocabulary (Eigen) shared by every layer.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace topomorph {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// Rigid or affine map of 3-space; points map as A·p + t.
using Affine3 = Eigen::Transform<double, 3, Eigen::Affine, Eigen::DontAlign>;
/// Axis-aligned box; an empty box has min > max.
using Box3 = Eigen::AlignedBox3d;

/// True when every coordinate is finite.
[[nodiscard]] inline bool is_finite(const Vec3& p) { return p.allFinite(); }

/// Bounding box of a point set (empty box for no points).
[[nodiscard]] inline Box3 bounding_box(const std::vector<Vec3>& points) {
  Box3 box;
  for (const auto& p : points) box.extend(p);
  return box;
}

}  // namespace topomorph
