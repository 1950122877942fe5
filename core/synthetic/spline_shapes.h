// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: B-spline control grids for procedural parts, placed at Greville abscissae so that
// straight lines and flat (bilinear) patches are reproduced exactly, with linear parametrisation.
#pragma once

#include <functional>
#include <vector>

#include "core/common/math.h"
#include "core/geometry/bspline_curve.h"
#include "core/geometry/bspline_sheet.h"

namespace topomorph {

/// Greville abscissae of the clamped uniform B-spline with n controls (see bspline_basis.h): n
/// parameters in [0,1], first 0 and last 1 (0.5 for n == 1). Placing control i at f(g_i) reproduces
/// any affine f exactly: Σ N_i(u) f(g_i) = f(u). \pre n >= 1.
[[nodiscard]] std::vector<double> greville_abscissae(std::size_t n);

/// Curve with n controls interpolating f at the Greville abscissae g_i (to ~1e-9 m); exactly f for
/// affine f (controls then at f(g_i), untouched by round-off). Metres.
[[nodiscard]] BSplineCurve curve_through(const std::function<Vec3(double)>& f, std::size_t n);

/// Straight curve a → b (point(u) = a + u (b − a) exactly), n controls.
[[nodiscard]] BSplineCurve line_curve(const Vec3& a, const Vec3& b, std::size_t n = 4);

/// Curve following the polyline `waypoints` (≥ 2) by arc length, with corners rounded by the spline;
/// starts and ends exactly at the first and last waypoint; straight when the waypoints are collinear
/// (controls on the polyline at the Greville abscissae, so the curve stays inside its hull).
[[nodiscard]] BSplineCurve polyline_curve(const std::vector<Vec3>& waypoints, std::size_t n);

/// Sheet with nu × nv controls (u-major) interpolating f at (g_i, g_j); exactly f for bilinear f.
[[nodiscard]] BSplineSheet sheet_through(const std::function<Vec3(double, double)>& f, std::size_t nu, std::size_t nv);

/// Flat parallelogram origin + u·du + v·dv, nu × nv controls; point(u, v) is exactly that.
[[nodiscard]] BSplineSheet flat_sheet(const Vec3& origin, const Vec3& du, const Vec3& dv, std::size_t nu = 4, std::size_t nv = 4);

/// Bilinear patch through four corners: p00 at (0,0), p10 at (1,0), p01 at (0,1), p11 at (1,1).
[[nodiscard]] BSplineSheet quad_sheet(const Vec3& p00, const Vec3& p10, const Vec3& p01, const Vec3& p11, std::size_t nu = 4,
                                      std::size_t nv = 4);

/// Controls mapped by an affine map (mirror, rotation), order kept, so a mirrored copy of a part has
/// mirrored parametrisation (what detect_symmetry expects of a reflection pair).
[[nodiscard]] std::vector<Vec3> mapped(const std::vector<Vec3>& points, const Affine3& map);

/// Reflection in the plane through `point` with normal `normal` (need not be unit).
[[nodiscard]] Affine3 reflection(const Vec3& point, const Vec3& normal);

/// Rotation by `angle` radians about the axis through `point` along `axis`.
[[nodiscard]] Affine3 rotation(const Vec3& point, const Vec3& axis, double angle);

}  // namespace topomorph
