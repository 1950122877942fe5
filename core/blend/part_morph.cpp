// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: geometric morphs of one aligned part pair.
#include "core/blend/part_morph.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/blend/geometry_util.h"
#include "core/geometry/frames.h"

namespace topomorph {
namespace {

constexpr double kTiny = 1e-9;

// Anchors of a curve: its ends, or an end and the middle when the ends nearly meet (a loop), so the
// anchor segment always spans the curve (the code's looped-curve case).
std::pair<double, double> anchors(const BSplineCurve& s, const BSplineCurve& t) {
  const auto looped = [](const BSplineCurve& c) {
    const double chord = (c.point(1.0) - c.point(0.0)).norm();
    const double reach = std::max((c.point(0.5) - c.point(0.0)).norm(), (c.point(0.5) - c.point(1.0)).norm());
    return chord < reach;
  };
  return looped(s) || looped(t) ? std::pair{0.0, 0.5} : std::pair{0.0, 1.0};
}

Mat3 sheet_frame(const BSplineSheet& s) {
  const std::size_t nu = s.count_u(), nv = s.count_v();
  Vec3 du = Vec3::Zero(), dv = Vec3::Zero();
  for (std::size_t i = 0; i < nu; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      if (i + 1 < nu) du += s.control(i + 1, j) - s.control(i, j);
      if (j + 1 < nv) dv += s.control(i, j + 1) - s.control(i, j);
    }
  Vec3 x = du.norm() > kTiny ? Vec3(du.normalized()) : (dv.norm() > kTiny ? any_perpendicular(dv) : Vec3(Vec3::UnitX()));
  Vec3 z = x.cross(dv);
  if (z.norm() < kTiny * std::max(1.0, dv.norm())) z = any_perpendicular(x);
  z.normalize();
  const Vec3 y = z.cross(x);
  Mat3 r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

}  // namespace

Mat3 minimal_rotation(const Vec3& a, const Vec3& b) {
  const double c = std::clamp(a.dot(b), -1.0, 1.0);
  if (c < -1.0 + 1e-12) {
    const Vec3 axis = any_perpendicular(a);
    return Eigen::AngleAxisd(std::numbers::pi, axis).toRotationMatrix();
  }
  const Vec3 v = a.cross(b);
  Mat3 k;
  k << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return Mat3::Identity() + k + k * k / (1.0 + c);
}

PartMorph encode_morph(const AlignedPartPair& pair) {
  if (detail::is_curve(pair.source)) {
    const BSplineCurve& s = std::get<BSplineCurve>(pair.source);
    const BSplineCurve& t = std::get<BSplineCurve>(pair.target);
    CurveMorph m;
    const auto [ua, ub] = anchors(s, t);
    m.anchor_a = {ua, 0.0};
    m.anchor_b = {ub, 0.0};
    m.source_a = s.point(ua);
    m.source_b = s.point(ub);
    m.target_a = t.point(ua);
    m.target_b = t.point(ub);
    m.linear = (m.source_b - m.source_a).norm() < kTiny || (m.target_b - m.target_a).norm() < kTiny;
    for (const Vec3& c : s.controls()) m.source_local.push_back(c - m.source_a);
    for (const Vec3& c : t.controls()) m.target_local.push_back(c - m.target_a);
    return m;
  }
  const BSplineSheet& s = std::get<BSplineSheet>(pair.source);
  const BSplineSheet& t = std::get<BSplineSheet>(pair.target);
  SheetMorph m;
  m.source_centre = detail::control_centroid(s.controls());
  m.target_centre = detail::control_centroid(t.controls());
  const Mat3 rs = sheet_frame(s), rt = sheet_frame(t);
  m.source_rotation = Eigen::Quaterniond(rs).normalized();
  m.target_rotation = Eigen::Quaterniond(rt).normalized();
  for (const Vec3& c : s.controls()) m.source_local.push_back(rs.transpose() * (c - m.source_centre));
  for (const Vec3& c : t.controls()) m.target_local.push_back(rt.transpose() * (c - m.target_centre));
  return m;
}

void morph_controls(const PartMorph& morph, double t, std::span<Vec3> out) {
  if (const auto* m = std::get_if<CurveMorph>(&morph)) {
    const std::size_t n = m->source_local.size();
    if (m->linear) {
      for (std::size_t i = 0; i < n; ++i)
        out[i] = (1.0 - t) * (m->source_local[i] + m->source_a) + t * (m->target_local[i] + m->target_a);
      return;
    }
    const Vec3 a = (1.0 - t) * m->source_a + t * m->target_a;
    const Vec3 b = (1.0 - t) * m->source_b + t * m->target_b;
    const Vec3 ds = m->source_b - m->source_a, dt = m->target_b - m->target_a, d = b - a;
    const double len = d.norm();
    if (len < kTiny) {
      for (std::size_t i = 0; i < n; ++i)
        out[i] = (1.0 - t) * (m->source_local[i] + m->source_a) + t * (m->target_local[i] + m->target_a);
      return;
    }
    const Vec3 dir = d / len;
    const Mat3 ms = (len / ds.norm()) * minimal_rotation(ds.normalized(), dir);
    const Mat3 mt = (len / dt.norm()) * minimal_rotation(dt.normalized(), dir);
    for (std::size_t i = 0; i < n; ++i) out[i] = a + (1.0 - t) * (ms * m->source_local[i]) + t * (mt * m->target_local[i]);
    return;
  }
  const auto& m = std::get<SheetMorph>(morph);
  const Vec3 c = (1.0 - t) * m.source_centre + t * m.target_centre;
  const Mat3 r = m.source_rotation.slerp(t, m.target_rotation).toRotationMatrix();
  const std::size_t n = m.source_local.size();
  for (std::size_t i = 0; i < n; ++i) out[i] = c + r * ((1.0 - t) * m.source_local[i] + t * m.target_local[i]);
}

void fold_controls(std::span<const Vec3> controls, const Vec3& p, double s, std::span<Vec3> out) {
  for (std::size_t i = 0; i < controls.size(); ++i) out[i] = p + s * (controls[i] - p);
}

bool two_handle_fit(std::span<Vec3> controls, const Vec3& p1, const Vec3& p2, const Vec3& q1, const Vec3& q2, double min_scale,
                    double max_scale) {
  const Vec3 v = p2 - p1, w = q2 - q1;
  const double lv = v.norm(), lw = w.norm();
  const double scale = lv > kTiny ? lw / lv : 0.0;
  if (lv < kTiny || lw < kTiny || scale < min_scale || scale > max_scale) {
    const Vec3 shift = 0.5 * ((q1 - p1) + (q2 - p2));
    for (Vec3& x : controls) x += shift;
    return false;
  }
  const Mat3 m = scale * minimal_rotation(v / lv, w / lw);
  for (Vec3& x : controls) x = q1 + m * (x - p1);
  return true;
}

}  // namespace topomorph
