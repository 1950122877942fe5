// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: clamped cubic B-spline curves.
#include "core/geometry/bspline_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/errors.h"
#include "core/geometry/bspline_basis.h"
#include "core/geometry/frames.h"

namespace topomorph {

BSplineCurve::BSplineCurve(std::vector<Vec3> controls) : controls_(std::move(controls)) {
  TOPOMORPH_CHECK(!controls_.empty(), "a B-spline curve needs at least one control point");
}

int BSplineCurve::degree() const { return spline_degree(controls_.size()); }

Vec3 BSplineCurve::point(double u) const {
  const BasisAtParameter b = clamped_basis(controls_.size(), u);
  Vec3 p = Vec3::Zero();
  for (std::size_t k = 0; k < b.count; ++k) p += b.weight[k] * controls_[b.first + k];
  return p;
}

Vec3 BSplineCurve::derivative(double u) const {
  const BasisAtParameter b = clamped_basis(controls_.size(), u);
  Vec3 d = Vec3::Zero();
  for (std::size_t k = 0; k < b.count; ++k) d += b.derivative[k] * controls_[b.first + k];
  return d;
}

CurveFrame BSplineCurve::frame(double u) const {
  Vec3 t = derivative(u);
  if (t.norm() < 1e-12) t = controls_.back() - controls_.front();
  const double h = 1e-4;
  const Vec3 t0 = derivative(std::max(0.0, u - h));
  const Vec3 t1 = derivative(std::min(1.0, u + h));
  return frame_from_tangent(t, t1 - t0);
}

std::vector<Vec3> BSplineCurve::sample(std::size_t count) const {
  std::vector<Vec3> out;
  out.reserve(count);
  if (count == 1) {
    out.push_back(point(0.5));
    return out;
  }
  for (std::size_t i = 0; i < count; ++i) out.push_back(point(static_cast<double>(i) / static_cast<double>(count - 1)));
  return out;
}

double BSplineCurve::length() const {
  // Polyline length converges quadratically; Richardson-extrapolate two resolutions.
  auto polyline = [this](std::size_t n) {
    double total = 0.0;
    Vec3 prev = point(0.0);
    for (std::size_t i = 1; i <= n; ++i) {
      const Vec3 cur = point(static_cast<double>(i) / static_cast<double>(n));
      total += (cur - prev).norm();
      prev = cur;
    }
    return total;
  };
  const std::size_t n = 64 * std::max<std::size_t>(controls_.size(), 4);
  const double coarse = polyline(n);
  const double fine = polyline(2 * n);
  return fine + (fine - coarse) / 3.0;
}

double BSplineCurve::closest_parameter(const Vec3& p) const {
  const std::size_t n = 16 * std::max<std::size_t>(controls_.size(), 4);
  double best_u = 0.0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(n);
    const double d = (point(u) - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best_u = u;
    }
  }
  // Safeguarded Newton on f(u) = C'(u)·(C(u) - p), using a finite-difference second derivative;
  // bounded iterations, and a step is only taken when it does not move the point away.
  const double h = 1.0 / static_cast<double>(n);
  double u = best_u;
  for (int iter = 0; iter < 20; ++iter) {
    const Vec3 c = point(u);
    const Vec3 d1 = derivative(u);
    const Vec3 d2 = (derivative(std::min(1.0, u + 1e-5)) - derivative(std::max(0.0, u - 1e-5))) / 2e-5;
    const double f = d1.dot(c - p);
    const double df = d2.dot(c - p) + d1.squaredNorm();
    if (std::abs(df) < 1e-300) break;
    const double next = std::clamp(u - f / df, std::max(0.0, best_u - h), std::min(1.0, best_u + h));
    if ((point(next) - p).squaredNorm() > (c - p).squaredNorm()) break;
    if (std::abs(next - u) < 1e-14) {
      u = next;
      break;
    }
    u = next;
  }
  return u;
}

Box3 BSplineCurve::bounding_box() const { return topomorph::bounding_box(controls_); }

void BSplineCurve::transform(const Affine3& map) {
  for (auto& c : controls_) c = map * c;
}

}  // namespace topomorph
