// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: tensor-product clamped bicubic B-spline sheets.
#include "core/geometry/bspline_sheet.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/common/errors.h"
#include "core/geometry/bspline_basis.h"
#include "core/geometry/frames.h"

namespace topomorph {

BSplineSheet::BSplineSheet(std::size_t count_u, std::size_t count_v, std::vector<Vec3> controls)
    : count_u_(count_u), count_v_(count_v), controls_(std::move(controls)) {
  TOPOMORPH_CHECK(count_u_ >= 1 && count_v_ >= 1, "a B-spline sheet needs at least one control point per direction");
  TOPOMORPH_CHECK(controls_.size() == count_u_ * count_v_,
                  "sheet grid " + std::to_string(count_u_) + "x" + std::to_string(count_v_) + " needs " +
                      std::to_string(count_u_ * count_v_) + " control points, got " + std::to_string(controls_.size()));
}

Vec3 BSplineSheet::point(double u, double v) const {
  const BasisAtParameter bu = clamped_basis(count_u_, u);
  const BasisAtParameter bv = clamped_basis(count_v_, v);
  Vec3 p = Vec3::Zero();
  for (std::size_t a = 0; a < bu.count; ++a) {
    Vec3 row = Vec3::Zero();
    for (std::size_t b = 0; b < bv.count; ++b) row += bv.weight[b] * control(bu.first + a, bv.first + b);
    p += bu.weight[a] * row;
  }
  return p;
}

SheetFrame BSplineSheet::frame(double u, double v) const {
  const BasisAtParameter bu = clamped_basis(count_u_, u);
  const BasisAtParameter bv = clamped_basis(count_v_, v);
  SheetFrame f{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  for (std::size_t a = 0; a < bu.count; ++a) {
    for (std::size_t b = 0; b < bv.count; ++b) {
      const Vec3& c = control(bu.first + a, bv.first + b);
      f.du += bu.derivative[a] * bv.weight[b] * c;
      f.dv += bu.weight[a] * bv.derivative[b] * c;
    }
  }
  Vec3 n = f.du.cross(f.dv);
  if (n.norm() < 1e-14) {
    // Degenerate point (collapsed row or a sheet of one control row): any direction perpendicular
    // to the non-zero tangent, so the normal is always unit and finite.
    n = any_perpendicular(f.du.norm() > f.dv.norm() ? f.du : f.dv);
  }
  f.normal = n.normalized();
  return f;
}

std::vector<Vec3> BSplineSheet::sample(std::size_t e) const {
  std::vector<Vec3> out;
  out.reserve(e * e);
  if (e == 1) {
    out.push_back(point(0.5, 0.5));
    return out;
  }
  const double step = 1.0 / static_cast<double>(e - 1);
  for (std::size_t i = 0; i < e; ++i)
    for (std::size_t j = 0; j < e; ++j) out.push_back(point(static_cast<double>(i) * step, static_cast<double>(j) * step));
  return out;
}

double BSplineSheet::area() const {
  // 4-point Gauss-Legendre on cells aligned with the knot spans (each span halved): the integrand
  // is smooth inside a span, so this is exact for planar sheets and converged to ~1e-9 elsewhere.
  static constexpr std::array<double, 4> x{-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  static constexpr std::array<double, 4> w{0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  auto cells = [](std::size_t n) {
    const int p = spline_degree(n);
    const std::size_t spans = p == 0 ? 1 : n - static_cast<std::size_t>(p);
    return 2 * spans;
  };
  const std::size_t cells_u = cells(count_u_), cells_v = cells(count_v_);
  const double hu = 1.0 / static_cast<double>(cells_u);
  const double hv = 1.0 / static_cast<double>(cells_v);
  double total = 0.0;
  for (std::size_t i = 0; i < cells_u; ++i) {
    for (std::size_t j = 0; j < cells_v; ++j) {
      for (std::size_t a = 0; a < 4; ++a) {
        for (std::size_t b = 0; b < 4; ++b) {
          const double u = (static_cast<double>(i) + 0.5 * (x[a] + 1.0)) * hu;
          const double v = (static_cast<double>(j) + 0.5 * (x[b] + 1.0)) * hv;
          const SheetFrame f = frame(u, v);
          total += w[a] * w[b] * f.du.cross(f.dv).norm();
        }
      }
    }
  }
  return total * 0.25 * hu * hv;
}

Vec2 BSplineSheet::closest_parameter(const Vec3& p) const {
  const std::size_t n = 8 * std::max<std::size_t>(std::max(count_u_, count_v_), 4);
  Vec2 best{0.0, 0.0};
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i <= n; ++i) {
    for (std::size_t j = 0; j <= n; ++j) {
      const Vec2 uv{static_cast<double>(i) / static_cast<double>(n), static_cast<double>(j) / static_cast<double>(n)};
      const double d = (point(uv.x(), uv.y()) - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = uv;
      }
    }
  }
  // Gauss-Newton on the tangent plane, clamped to the cell neighbourhood and to [0,1]²; a step is
  // kept only if it brings the point closer, so the loop is bounded and never diverges.
  const double h = 1.0 / static_cast<double>(n);
  const Vec2 lo{std::max(0.0, best.x() - h), std::max(0.0, best.y() - h)};
  const Vec2 hi{std::min(1.0, best.x() + h), std::min(1.0, best.y() + h)};
  Vec2 uv = best;
  for (int iter = 0; iter < 20; ++iter) {
    const SheetFrame f = frame(uv.x(), uv.y());
    const Vec3 r = point(uv.x(), uv.y()) - p;
    Eigen::Matrix2d jtj;
    jtj << f.du.dot(f.du), f.du.dot(f.dv), f.du.dot(f.dv), f.dv.dot(f.dv);
    const Vec2 jtr{f.du.dot(r), f.dv.dot(r)};
    if (std::abs(jtj.determinant()) < 1e-300) break;
    Vec2 next = uv - jtj.ldlt().solve(jtr);
    next = next.cwiseMax(lo).cwiseMin(hi);
    if (!next.allFinite() || (point(next.x(), next.y()) - p).squaredNorm() > r.squaredNorm()) break;
    const bool converged = (next - uv).norm() < 1e-14;
    uv = next;
    if (converged) break;
  }
  return uv;
}

Box3 BSplineSheet::bounding_box() const { return topomorph::bounding_box(controls_); }

void BSplineSheet::transform(const Affine3& map) {
  for (auto& c : controls_) c = map * c;
}

}  // namespace topomorph
