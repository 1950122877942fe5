// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: local frames along a part's skeleton.
#include "core/blend/skeleton_frames.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/errors.h"
#include "core/geometry/frames.h"

namespace topomorph {
namespace {

double param(std::size_t i, std::size_t n) { return static_cast<double>(i) / static_cast<double>(n - 1); }

Eigen::Quaterniond to_quaternion(const Vec3& x, const Vec3& y, const Vec3& z) {
  Mat3 m;
  m.col(0) = x;
  m.col(1) = y;
  m.col(2) = z;
  return Eigen::Quaterniond(m).normalized();
}

// Closest point to p on segment [a, b]: returns (squared distance, fraction along it).
std::pair<double, double> project_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return {(a + s * ab - p).squaredNorm(), s};
}

// Closest point to p on triangle (a, b, c) (Ericson, Real-Time Collision Detection §5.1.5):
// returns the squared distance and barycentric weights of b and c.
struct TriangleProjection {
  double squared_distance;
  double wb;
  double wc;
};
TriangleProjection project_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  auto done = [&](double wb, double wc) { return TriangleProjection{(a + wb * ab + wc * ac - p).squaredNorm(), wb, wc}; };
  if (d1 <= 0.0 && d2 <= 0.0) return done(0.0, 0.0);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return done(1.0, 0.0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return done(d1 / (d1 - d3), 0.0);
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return done(0.0, 1.0);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return done(0.0, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return done(1.0 - w, w);
  }
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) return done(0.0, 0.0);  // degenerate triangle: its first corner
  return done(vb / denom, vc / denom);
}

// Rotation-minimising frames by double reflection (Wang, Jüttler, Zheng, Liu 2008, Alg. "double
// reflection"): each frame is reflected across the bisector plane of consecutive points, then
// across the plane that maps the reflected tangent onto the next tangent.
void curve_frames(const BSplineCurve& curve, std::size_t n, std::vector<Vec3>& points,
                  std::vector<Eigen::Quaterniond>& rotations) {
  points.resize(n);
  std::vector<Vec3> tangents(n);
  for (std::size_t i = 0; i < n; ++i) points[i] = curve.point(param(i, n));
  const Vec3 chord = points.back() - points.front();
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 t = curve.derivative(param(i, n));
    if (!(t.norm() > 1e-12 * std::max(1.0, chord.norm()))) {
      // A stalled parameter (coinciding controls): the local polyline direction, else the chord.
      t = points[std::min(i + 1, n - 1)] - points[i == 0 ? 0 : i - 1];
      if (!(t.norm() > 0.0)) t = chord.norm() > 0.0 ? chord : Vec3::UnitX();
    }
    tangents[i] = t.normalized();
  }
  rotations.resize(n);
  Vec3 r = any_perpendicular(tangents[0]);
  rotations[0] = to_quaternion(tangents[0], r, tangents[0].cross(r));
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec3 v1 = points[i + 1] - points[i];
    const double c1 = v1.squaredNorm();
    Vec3 rl = r, tl = tangents[i];
    if (c1 > 0.0) {
      rl = r - (2.0 / c1) * v1.dot(r) * v1;
      tl = tangents[i] - (2.0 / c1) * v1.dot(tangents[i]) * v1;
    }
    const Vec3 v2 = tangents[i + 1] - tl;
    const double c2 = v2.squaredNorm();
    Vec3 next = c2 > 0.0 ? Vec3(rl - (2.0 / c2) * v2.dot(rl) * v2) : rl;
    // Re-orthogonalise against the tangent (rounding, or a tangent that turned back on itself).
    next -= next.dot(tangents[i + 1]) * tangents[i + 1];
    r = next.norm() > 1e-12 ? Vec3(next.normalized()) : any_perpendicular(tangents[i + 1]);
    Eigen::Quaterniond q = to_quaternion(tangents[i + 1], r, tangents[i + 1].cross(r));
    if (q.dot(rotations[i]) < 0.0) q.coeffs() = -q.coeffs();  // one hemisphere, for interpolation
    rotations[i + 1] = q;
  }
}

void sheet_frames(const BSplineSheet& sheet, std::size_t n, std::vector<Vec3>& points,
                  std::vector<Eigen::Quaterniond>& rotations) {
  points.resize(n * n);
  rotations.resize(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double u = param(i, n), v = param(j, n);
      const SheetFrame f = sheet.frame(u, v);
      const Vec3 z = f.normal.norm() > 0.0 ? Vec3(f.normal.normalized()) : Vec3::UnitZ();
      Vec3 x = f.du - f.du.dot(z) * z;
      if (!(x.norm() > 1e-12 * std::max(1.0, f.du.norm()))) x = f.dv.cross(z);
      x = x.norm() > 0.0 ? Vec3(x.normalized()) : any_perpendicular(z);
      points[i * n + j] = sheet.point(u, v);
      rotations[i * n + j] = to_quaternion(x, z.cross(x), z);
    }
}

// Weighted blend of unit quaternions on the first one's hemisphere, normalised.
Eigen::Quaterniond blend(const Eigen::Quaterniond* q, const double* w, std::size_t count) {
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (std::size_t k = 0; k < count; ++k) {
    const double sign = q[k].dot(q[0]) < 0.0 ? -1.0 : 1.0;
    sum += sign * w[k] * q[k].coeffs();
  }
  Eigen::Quaterniond out;
  out.coeffs() = sum.norm() > 0.0 ? Eigen::Vector4d(sum.normalized()) : q[0].coeffs();
  return out;
}

}  // namespace

SkeletonFrames::SkeletonFrames(const PartGeometry& skeleton, const SkeletonFrameOptions& options) {
  if (const auto* curve = std::get_if<BSplineCurve>(&skeleton)) {
    TOPOMORPH_CHECK(options.curve_samples >= 2, "skeleton frames need at least 2 curve samples");
    kind_ = PartKind::Curve;
    n_ = options.curve_samples;
    curve_frames(*curve, n_, points_, rotations_);
  } else {
    TOPOMORPH_CHECK(options.sheet_samples >= 2, "skeleton frames need at least 2 sheet samples per direction");
    kind_ = PartKind::Sheet;
    n_ = options.sheet_samples;
    sheet_frames(std::get<BSplineSheet>(skeleton), n_, points_, rotations_);
  }
}

void SkeletonFrames::align_twist(const std::vector<std::pair<const SkeletonFrames*, double>>& references) {
  if (kind_ != PartKind::Curve) return;
  double sin_sum = 0.0, cos_sum = 0.0;
  for (const auto& [ref, weight] : references) {
    if (ref == nullptr || ref->kind_ != PartKind::Curve || !(weight > 0.0)) continue;
    for (std::size_t i = 0; i < n_; ++i) {
      const Mat3 own = rotations_[i].toRotationMatrix();
      const Vec3 t = own.col(0), normal = own.col(1), binormal = own.col(2);
      const Vec3 other = ref->at(param(i, n_), 0.0).axes.col(1);
      // The reference normal in this frame's normal plane; its length weighs the sample (a
      // reference normal along this tangent says nothing about twist).
      const Vec3 p = other - other.dot(t) * t;
      sin_sum += weight * p.dot(binormal);
      cos_sum += weight * p.dot(normal);
    }
  }
  if (!(std::hypot(sin_sum, cos_sum) > 0.0)) return;
  const double angle = std::atan2(sin_sum, cos_sum);
  // Rotating about the tangent (the frame's first axis) is a right multiplication in frame terms.
  const Eigen::Quaterniond twist(Eigen::AngleAxisd(angle, Vec3::UnitX()));
  for (auto& q : rotations_) q = (q * twist).normalized();
}

SkeletonFrame SkeletonFrames::at(double u, double v) const {
  SkeletonFrame f;
  u = std::clamp(std::isfinite(u) ? u : 0.0, 0.0, 1.0);
  v = std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 1.0);
  const double scale = static_cast<double>(n_ - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(u * scale), n_ - 2);
  const double s = u * scale - static_cast<double>(i);
  if (kind_ == PartKind::Curve) {
    f.origin = (1.0 - s) * points_[i] + s * points_[i + 1];
    const double w[2] = {1.0 - s, s};
    f.axes = blend(&rotations_[i], w, 2).toRotationMatrix();
    return f;
  }
  const std::size_t j = std::min(static_cast<std::size_t>(v * scale), n_ - 2);
  const double r = v * scale - static_cast<double>(j);
  const std::size_t k00 = i * n_ + j, k10 = (i + 1) * n_ + j;
  const double w[4] = {(1 - s) * (1 - r), s * (1 - r), (1 - s) * r, s * r};
  const Eigen::Quaterniond q[4] = {rotations_[k00], rotations_[k10], rotations_[k00 + 1], rotations_[k10 + 1]};
  f.origin = w[0] * points_[k00] + w[1] * points_[k10] + w[2] * points_[k00 + 1] + w[3] * points_[k10 + 1];
  f.axes = blend(q, w, 4).toRotationMatrix();
  return f;
}

SkeletonCoord SkeletonFrames::encode(const Vec3& p) const {
  SkeletonCoord c;
  const double scale = static_cast<double>(n_ - 1);
  if (kind_ == PartKind::Curve) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < n_; ++i) {
      const auto [d2, s] = project_segment(p, points_[i], points_[i + 1]);
      if (d2 < best) {
        best = d2;
        c.u = (static_cast<double>(i) + s) / scale;
      }
    }
  } else {
    // Nearest grid node: a coarse grid first, then steepest descent over the 8 neighbours on the
    // fine grid (sheets are gently curved, so the descent reaches the global nearest node).
    const std::size_t stride = std::max<std::size_t>(1, (n_ - 1) / 8);
    std::size_t bi = 0, bj = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n_; i += stride)
      for (std::size_t j = 0; j < n_; j += stride) {
        const double d2 = (points_[i * n_ + j] - p).squaredNorm();
        if (d2 < best) {
          best = d2;
          bi = i;
          bj = j;
        }
      }
    for (bool moved = true; moved;) {
      moved = false;
      const std::size_t ci = bi, cj = bj;
      for (std::size_t i = ci == 0 ? 0 : ci - 1; i <= std::min(ci + 1, n_ - 1); ++i)
        for (std::size_t j = cj == 0 ? 0 : cj - 1; j <= std::min(cj + 1, n_ - 1); ++j) {
          const double d2 = (points_[i * n_ + j] - p).squaredNorm();
          if (d2 < best) {
            best = d2;
            bi = i;
            bj = j;
            moved = true;
          }
        }
    }
    // Exact projection onto the triangles of the (up to four) quads around that node.
    best = std::numeric_limits<double>::infinity();
    c.u = param(bi, n_);
    c.v = param(bj, n_);
    for (std::size_t i = bi == 0 ? 0 : bi - 1; i <= std::min(bi, n_ - 2); ++i)
      for (std::size_t j = bj == 0 ? 0 : bj - 1; j <= std::min(bj, n_ - 2); ++j) {
        const Vec3& a = points_[i * n_ + j];
        const Vec3& b = points_[(i + 1) * n_ + j];
        const Vec3& d = points_[i * n_ + j + 1];
        const Vec3& e = points_[(i + 1) * n_ + j + 1];
        // Two triangles (a, b, e) and (a, e, d) in parameter units: a = (0,0), b = (1,0),
        // e = (1,1), d = (0,1).
        const TriangleProjection t1 = project_triangle(p, a, b, e);
        if (t1.squared_distance < best) {
          best = t1.squared_distance;
          c.u = (static_cast<double>(i) + t1.wb + t1.wc) / scale;
          c.v = (static_cast<double>(j) + t1.wc) / scale;
        }
        const TriangleProjection t2 = project_triangle(p, a, e, d);
        if (t2.squared_distance < best) {
          best = t2.squared_distance;
          c.u = (static_cast<double>(i) + t2.wb) / scale;
          c.v = (static_cast<double>(j) + t2.wb + t2.wc) / scale;
        }
      }
  }
  const SkeletonFrame f = at(c.u, c.v);
  c.local = f.axes.transpose() * (p - f.origin);
  return c;
}

}  // namespace topomorph
