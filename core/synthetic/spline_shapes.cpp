// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: B-spline control grids for procedural parts.
#include "core/synthetic/spline_shapes.h"

#include <algorithm>

#include "core/common/errors.h"
#include "core/geometry/bspline_basis.h"

namespace topomorph {
namespace {
constexpr int kCollocationSweeps = 12;
constexpr double kCollocationTolerance = 1e-9;  // metres; below it the residual is round-off
}  // namespace

std::vector<double> greville_abscissae(std::size_t n) {
  TOPOMORPH_CHECK(n >= 1, "greville_abscissae: a spline needs at least one control");
  const int p = spline_degree(n);
  if (p == 0) return {0.5};
  // Knots as in bspline_basis.cpp: p+1 zeros, i/(n-p) inside, p+1 ones.
  const auto knot = [&](std::size_t i) {
    const auto pp = static_cast<std::size_t>(p);
    if (i <= pp) return 0.0;
    if (i >= n) return 1.0;
    return static_cast<double>(i - pp) / static_cast<double>(n - pp);
  };
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0.0;
    for (int k = 1; k <= p; ++k) s += knot(i + static_cast<std::size_t>(k));
    g[i] = s / p;
  }
  g.front() = 0.0;
  g.back() = 1.0;
  return g;
}

BSplineCurve curve_through(const std::function<Vec3(double)>& f, std::size_t n) {
  const std::vector<double> g = greville_abscissae(n);
  std::vector<Vec3> target;
  for (double u : g) target.push_back(f(u));
  BSplineCurve curve(target);
  // Collocation at the Greville abscissae by Jacobi sweeps (the collocation matrix is diagonally
  // dominant), so curved parts (rims, bends) pass through f(g_i). An affine f is already reproduced;
  // the residual is then round-off and is left alone, so straight parts stay exactly straight.
  for (int sweep = 0; sweep < kCollocationSweeps; ++sweep) {
    double worst = 0.0;
    std::vector<Vec3> residual(n);
    for (std::size_t i = 0; i < n; ++i) {
      residual[i] = target[i] - curve.point(g[i]);
      worst = std::max(worst, residual[i].norm());
    }
    if (worst < kCollocationTolerance) break;
    for (std::size_t i = 0; i < n; ++i) curve.controls()[i] += residual[i];
  }
  return curve;
}

BSplineCurve line_curve(const Vec3& a, const Vec3& b, std::size_t n) {
  return curve_through([&](double u) -> Vec3 { return a + u * (b - a); }, n);
}

BSplineCurve polyline_curve(const std::vector<Vec3>& waypoints, std::size_t n) {
  TOPOMORPH_CHECK(waypoints.size() >= 2, "polyline_curve: needs at least two waypoints");
  std::vector<double> length{0.0};
  for (std::size_t i = 1; i < waypoints.size(); ++i) length.push_back(length.back() + (waypoints[i] - waypoints[i - 1]).norm());
  const double total = length.back();
  TOPOMORPH_CHECK(total > 0.0, "polyline_curve: the waypoints coincide");
  // Controls on the polyline itself (no collocation): the spline cuts the corners smoothly
  // instead of overshooting them.
  const auto along = [&](double u) -> Vec3 {
    const double s = u * total;
    const auto it = std::upper_bound(length.begin(), length.end(), s);
    std::size_t k = static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(it - length.begin(), 1, static_cast<std::ptrdiff_t>(length.size()) - 1));
    const double span = length[k] - length[k - 1];
    const double t = span > 0.0 ? (s - length[k - 1]) / span : 0.0;
    return waypoints[k - 1] + std::clamp(t, 0.0, 1.0) * (waypoints[k] - waypoints[k - 1]);
  };
  std::vector<Vec3> controls;
  for (double g : greville_abscissae(n)) controls.push_back(along(g));
  return BSplineCurve(std::move(controls));
}

BSplineSheet sheet_through(const std::function<Vec3(double, double)>& f, std::size_t nu, std::size_t nv) {
  const std::vector<double> gu = greville_abscissae(nu), gv = greville_abscissae(nv);
  std::vector<Vec3> target;
  target.reserve(nu * nv);
  for (double u : gu)
    for (double v : gv) target.push_back(f(u, v));
  BSplineSheet sheet(nu, nv, target);
  for (int sweep = 0; sweep < kCollocationSweeps; ++sweep) {  // as in curve_through
    double worst = 0.0;
    std::vector<Vec3> residual(nu * nv);
    for (std::size_t i = 0; i < nu; ++i)
      for (std::size_t j = 0; j < nv; ++j) {
        residual[i * nv + j] = target[i * nv + j] - sheet.point(gu[i], gv[j]);
        worst = std::max(worst, residual[i * nv + j].norm());
      }
    if (worst < kCollocationTolerance) break;
    for (std::size_t k = 0; k < nu * nv; ++k) sheet.controls()[k] += residual[k];
  }
  return sheet;
}

BSplineSheet flat_sheet(const Vec3& origin, const Vec3& du, const Vec3& dv, std::size_t nu, std::size_t nv) {
  return sheet_through([&](double u, double v) -> Vec3 { return origin + u * du + v * dv; }, nu, nv);
}

BSplineSheet quad_sheet(const Vec3& p00, const Vec3& p10, const Vec3& p01, const Vec3& p11, std::size_t nu, std::size_t nv) {
  return sheet_through(
      [&](double u, double v) -> Vec3 { return (1 - u) * ((1 - v) * p00 + v * p01) + u * ((1 - v) * p10 + v * p11); }, nu, nv);
}

std::vector<Vec3> mapped(const std::vector<Vec3>& points, const Affine3& map) {
  std::vector<Vec3> out;
  out.reserve(points.size());
  for (const Vec3& p : points) out.push_back(map * p);
  return out;
}

Affine3 reflection(const Vec3& point, const Vec3& normal) {
  const Vec3 n = normal.normalized();
  Affine3 map = Affine3::Identity();
  map.linear() = Mat3::Identity() - 2.0 * n * n.transpose();
  map.translation() = 2.0 * n.dot(point) * n;
  return map;
}

Affine3 rotation(const Vec3& point, const Vec3& axis, double angle) {
  Affine3 map = Affine3::Identity();
  map.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  map.translation() = point - map.linear() * point;
  return map;
}

}  // namespace topomorph
