// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: small operations on part geometry (curve or sheet) shared by the blending files.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "core/graph/contact.h"
#include "core/graph/part.h"

namespace topomorph::detail {

[[nodiscard]] inline bool is_curve(const PartGeometry& g) { return std::holds_alternative<BSplineCurve>(g); }
[[nodiscard]] const std::vector<Vec3>& controls_of(const PartGeometry& g);
/// Point at a coordinate (curves read u).
[[nodiscard]] Vec3 point_at(const PartGeometry& g, PartCoord c);
/// Point of a control grid (count_v = 1 for a curve) at a coordinate, without building a spline.
[[nodiscard]] Vec3 grid_point(std::span<const Vec3> controls, std::size_t count_u, std::size_t count_v, PartCoord c);
/// Coordinate of the closest point to p.
[[nodiscard]] PartCoord project(const PartGeometry& g, const Vec3& p);
/// Uniform samples: e along a curve, e × e over a sheet (u-major).
[[nodiscard]] std::vector<Vec3> sample(const PartGeometry& g, std::size_t e);
/// Mean of the control points.
[[nodiscard]] Vec3 control_centroid(std::span<const Vec3> controls);
/// The closest pair of points of two parts: (coordinate on a, coordinate on b).
[[nodiscard]] std::pair<PartCoord, PartCoord> closest_coords(const PartGeometry& a, const PartGeometry& b);
/// Diagonal of the control points' box (metres; 0 for an empty set).
[[nodiscard]] double diagonal(std::span<const Vec3> controls);
/// The geometry with every control at p (a part collapsed to a point), same kind and grid.
[[nodiscard]] PartGeometry collapsed(const PartGeometry& g, const Vec3& p);

}  // namespace topomorph::detail
