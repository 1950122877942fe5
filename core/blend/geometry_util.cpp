// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: small operations on part geometry.
#include "core/blend/geometry_util.h"

#include <algorithm>
#include <limits>

#include "core/geometry/bspline_basis.h"

namespace topomorph::detail {

const std::vector<Vec3>& controls_of(const PartGeometry& g) {
  return std::visit([](const auto& x) -> const std::vector<Vec3>& { return x.controls(); }, g);
}

Vec3 point_at(const PartGeometry& g, PartCoord c) {
  if (is_curve(g)) return std::get<BSplineCurve>(g).point(c.u);
  return std::get<BSplineSheet>(g).point(c.u, c.v);
}

Vec3 grid_point(std::span<const Vec3> controls, std::size_t count_u, std::size_t count_v, PartCoord c) {
  const BasisValues bu = clamped_basis_values(count_u, c.u);
  if (count_v == 1) {
    Vec3 p = Vec3::Zero();
    for (std::size_t k = 0; k < bu.count; ++k) p += bu.weight[k] * controls[bu.first + k];
    return p;
  }
  const BasisValues bv = clamped_basis_values(count_v, c.v);
  Vec3 p = Vec3::Zero();
  for (std::size_t a = 0; a < bu.count; ++a) {
    Vec3 row = Vec3::Zero();
    const std::size_t base = (bu.first + a) * count_v + bv.first;
    for (std::size_t b = 0; b < bv.count; ++b) row += bv.weight[b] * controls[base + b];
    p += bu.weight[a] * row;
  }
  return p;
}

PartCoord project(const PartGeometry& g, const Vec3& p) {
  if (is_curve(g)) return {std::get<BSplineCurve>(g).closest_parameter(p), 0.0};
  const Vec2 uv = std::get<BSplineSheet>(g).closest_parameter(p);
  return {uv.x(), uv.y()};
}

std::vector<Vec3> sample(const PartGeometry& g, std::size_t e) {
  return std::visit([e](const auto& x) { return x.sample(e); }, g);
}

Vec3 control_centroid(std::span<const Vec3> controls) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : controls) c += x;
  return controls.empty() ? c : Vec3(c / static_cast<double>(controls.size()));
}

std::pair<PartCoord, PartCoord> closest_coords(const PartGeometry& a, const PartGeometry& b) {
  // Dense samples of both, the closest pair, then alternating projections (converges in a few steps
  // for the smooth, well separated parts of a structure graph).
  const std::size_t ea = is_curve(a) ? 33 : 9, eb = is_curve(b) ? 33 : 9;
  const std::vector<Vec3> sa = sample(a, ea), sb = sample(b, eb);
  std::size_t bi = 0, bj = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < sa.size(); ++i)
    for (std::size_t j = 0; j < sb.size(); ++j) {
      const double d = (sa[i] - sb[j]).squaredNorm();
      if (d < best) {
        best = d;
        bi = i;
        bj = j;
      }
    }
  const auto coord_of = [](std::size_t idx, std::size_t e, bool curve) {
    if (curve) return PartCoord{static_cast<double>(idx) / static_cast<double>(e - 1), 0.0};
    return PartCoord{static_cast<double>(idx / e) / static_cast<double>(e - 1),
                     static_cast<double>(idx % e) / static_cast<double>(e - 1)};
  };
  PartCoord ca = coord_of(bi, ea, is_curve(a)), cb = coord_of(bj, eb, is_curve(b));
  for (int iter = 0; iter < 3; ++iter) {
    cb = project(b, point_at(a, ca));
    ca = project(a, point_at(b, cb));
  }
  return {ca, cb};
}

double diagonal(std::span<const Vec3> controls) {
  if (controls.empty()) return 0.0;
  Box3 box;
  for (const Vec3& c : controls) box.extend(c);
  return box.diagonal().norm();
}

PartGeometry collapsed(const PartGeometry& g, const Vec3& p) {
  if (is_curve(g)) return BSplineCurve(std::vector<Vec3>(std::get<BSplineCurve>(g).control_count(), p));
  const BSplineSheet& s = std::get<BSplineSheet>(g);
  return BSplineSheet(s.count_u(), s.count_v(), std::vector<Vec3>(s.control_count(), p));
}

}  // namespace topomorph::detail
