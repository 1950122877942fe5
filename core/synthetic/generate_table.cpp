// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: procedural tables (thesis §3.6, "tables"). Front is −y, left is +x.
#include <cmath>
#include <numbers>

#include "core/synthetic/generators.h"
#include "core/synthetic/shape_builder.h"
#include "core/synthetic/spline_shapes.h"

namespace topomorph {

using detail::mapped_curve;
using detail::mirror_x;
using detail::mirror_y;
using detail::ShapeBuilder;

GeneratedShape generate_table(const ShapeOptions& options, std::uint64_t seed) {
  Rng rng(seed);
  ShapeBuilder b("table");
  const int top_shape = rng.uniform_int(0, 2);  // 0 rectangular, 1 square, 2 round-ish
  double length = rng.uniform(0.9, 1.8), width = rng.uniform(0.6, 1.0);
  const double side = rng.uniform(0.7, 1.0), diameter = rng.uniform(0.7, 1.2);
  const double height = rng.uniform(0.72, 0.76), top_thickness = rng.uniform(0.025, 0.04);
  // 0 four legs (35 %), 1 pedestal (25 %), 2 crossed legs (15 %, the rarest in real rooms), 3 trestle (25 %).
  const double base_u = rng.uniform();
  const int base_draw = base_u < 0.35 ? 0 : base_u < 0.6 ? 1 : base_u < 0.75 ? 2 : 3;
  const bool aprons = rng.chance(0.5), shelf = rng.chance(0.35), cross_stretcher = rng.chance(0.6);
  const double leg_radius = rng.uniform(0.02, 0.035), splay = rng.chance(0.3) ? rng.uniform(0.01, 0.03) : 0.0;
  const double leg_inset = rng.uniform(0.05, 0.08), apron_height = rng.uniform(0.07, 0.12);
  const int feet = rng.uniform_int(3, 4);
  const double feet_phase = rng.uniform(0.0, 2.0 * std::numbers::pi / feet);
  const double shelf_z = rng.uniform(0.15, 0.25), panel_taper = rng.uniform(0.6, 1.0);
  if (top_shape == 1) length = width = side;
  if (top_shape == 2) length = width = diameter;
  // Round tops stand on four legs or a pedestal; crossed legs and trestles need long edges.
  const int base = top_shape == 2 ? (base_draw == 2 ? 0 : base_draw == 3 ? 1 : base_draw) : base_draw;
  const bool rectangular = top_shape != 2;
  const double h = height;

  PartId top;
  if (rectangular) {
    top = b.sheet("top", flat_sheet({-length / 2, -width / 2, h}, {length, 0, 0}, {0, width, 0}, 5, 4), top_thickness);
  } else {
    // Round-ish: the square mapped towards a disc (beta < 1 keeps the corners regular).
    const double r = diameter / 2, beta = 0.9;
    top = b.sheet("top",
                  sheet_through(
                      [&](double u, double v) -> Vec3 {
                        const double s = 2 * u - 1, t = 2 * v - 1;
                        return {r * s * std::sqrt(1 - beta * t * t / 2), r * t * std::sqrt(1 - beta * s * s / 2), h};
                      },
                      5, 5),
                  top_thickness);
  }

  std::vector<PartId> legs;  // fl, fr, bl, br where the base has corner legs
  if (base == 0) {
    const bool square = !rectangular || top_shape == 1;
    Vec3 corner = rectangular ? Vec3(length / 2 - leg_inset, -(width / 2 - leg_inset), h)
                              : Vec3(0.3 * diameter / std::sqrt(2.0), -0.3 * diameter / std::sqrt(2.0), h);
    const BSplineCurve fl = line_curve(corner + Vec3(splay, -splay, -h), corner, 5);
    if (square) {
      // Square or round top: the four legs are one rotation group (fl → bl → br → fr by 90°).
      const char* labels[4] = {"leg.front.left", "leg.back.left", "leg.back.right", "leg.front.right"};
      PartId ids[4];
      for (int k = 0; k < 4; ++k) {
        ids[k] =
            b.curve(labels[k], mapped_curve(fl, rotation(Vec3::Zero(), Vec3::UnitZ(), k * std::numbers::pi / 2)), leg_radius);
        b.attach(top, ids[k], {1, 0});
      }
      legs = {ids[0], ids[3], ids[1], ids[2]};
      b.group({ids[0], ids[1], ids[2], ids[3]}, SymmetryKind::Rotation);
    } else {
      const BSplineCurve bl(mirror_y(fl.controls()));
      legs = {b.curve("leg.front.left", fl, leg_radius),
              b.curve("leg.front.right", BSplineCurve(mirror_x(fl.controls())), leg_radius),
              b.curve("leg.back.left", bl, leg_radius),
              b.curve("leg.back.right", BSplineCurve(mirror_x(bl.controls())), leg_radius)};
      for (PartId leg : legs) b.attach(top, leg, {1, 0});
      b.group({legs[0], legs[1]}, SymmetryKind::Reflection);
      b.group({legs[2], legs[3]}, SymmetryKind::Reflection);
    }
    if (shelf && rectangular) {
      const double t = shelf_z / h;  // legs are linear in u
      const PartId s = b.sheet(
          "shelf", quad_sheet(b.point(legs[1], t), b.point(legs[0], t), b.point(legs[3], t), b.point(legs[2], t), 4, 4), 0.02);
      b.attach(legs[1], s, {0, 0});
      b.attach(legs[0], s, {1, 0});
      b.attach(legs[3], s, {0, 1});
      b.attach(legs[2], s, {1, 1});
    }
  } else if (base == 1) {
    const double hub = 0.08, reach = 0.32 * std::min(length, width) + 0.1;
    const PartId post = b.curve("leg.pedestal", line_curve({0, 0, hub}, {0, 0, h}, 4), rng.uniform(0.04, 0.06));
    b.attach(top, post, {1, 0});
    const BSplineCurve foot0 = polyline_curve({{0, 0, hub}, {0.5 * reach, 0, hub - 0.03}, {reach, 0, 0.025}}, 5);
    std::vector<PartId> star;
    for (int k = 0; k < feet; ++k) {
      const double angle = feet_phase + 2.0 * std::numbers::pi * k / feet;
      const PartId foot = b.curve("leg.foot", mapped_curve(foot0, rotation(Vec3::Zero(), Vec3::UnitZ(), angle)), 0.025);
      b.attach(post, foot, {0, 0});
      star.push_back(foot);
    }
    b.group(star, SymmetryKind::Rotation);
  } else if (base == 2) {
    // Two X frames at the ends; each leg is named by the corner its foot stands on.
    const double xe = length / 2 - 0.12, ye = width / 2 - 0.06;
    const BSplineCurve a = line_curve({xe, -ye, 0}, {xe, ye, h}, 6);
    const BSplineCurve c(mirror_y(a.controls()));
    const PartId fl = b.curve("leg.front.left", a, leg_radius), bl = b.curve("leg.back.left", c, leg_radius);
    const PartId fr = b.curve("leg.front.right", BSplineCurve(mirror_x(a.controls())), leg_radius);
    const PartId br = b.curve("leg.back.right", BSplineCurve(mirror_x(c.controls())), leg_radius);
    for (PartId leg : {fl, bl, fr, br}) b.attach(top, leg, {1, 0});
    // The crossing: with 6 controls the interior snap leaves both end controls alone.
    b.attach(fl, bl, {0.5, 0});
    b.attach(fr, br, {0.5, 0});
    b.group({fl, fr}, SymmetryKind::Reflection);
    b.group({bl, br}, SymmetryKind::Reflection);
    legs = {fl, fr, bl, br};
    if (cross_stretcher) {
      const PartId s = b.curve("stretcher", line_curve(b.point(fr, 0.5), b.point(fl, 0.5), 4), 0.6 * leg_radius);
      b.attach(fr, s, {0, 0});
      b.attach(fl, s, {1, 0});
    }
  } else {
    const double xe = length / 2 - 0.15, yb = width / 2 - 0.1, z0 = 0.04;
    const PartId foot_l =
        b.curve("leg.foot.left", line_curve({xe, -(width / 2 - 0.04), z0}, {xe, width / 2 - 0.04, z0}, 4), 0.04);
    const PartId foot_r = b.curve("leg.foot.right", BSplineCurve(mirror_x(b.part(foot_l).controls())), 0.04);
    const BSplineSheet panel =
        quad_sheet({xe, -yb, z0}, {xe, yb, z0}, {xe, -yb * panel_taper, h}, {xe, yb * panel_taper, h}, 4, 4);
    const PartId panel_l = b.sheet("leg.panel.left", panel, 0.04);
    const PartId panel_r = b.sheet("leg.panel.right", detail::mapped_sheet(panel, reflection(Vec3::Zero(), Vec3::UnitX())), 0.04);
    b.attach(foot_l, panel_l, {0.5, 0}, true);
    b.attach(top, panel_l, {0.5, 1}, true);
    b.attach(foot_r, panel_r, {0.5, 0}, true);
    b.attach(top, panel_r, {0.5, 1}, true);
    const PartId s = b.curve("stretcher", line_curve(b.point(panel_r, 0.5, 0.5), b.point(panel_l, 0.5, 0.5), 4), 0.03);
    b.attach(panel_r, s, {0, 0});
    b.attach(panel_l, s, {1, 0});
    b.group({panel_l, panel_r}, SymmetryKind::Reflection);
    b.group({foot_l, foot_r}, SymmetryKind::Reflection);
  }

  // Aprons: boards under the top's edges, between the leg lines.
  if (aprons && rectangular && (base == 0 || base == 2)) {
    const double xa = base == 0 ? length / 2 - leg_inset : length / 2 - 0.12;
    const double ya = base == 0 ? width / 2 - leg_inset : width / 2 - 0.06;
    const double z0 = h - apron_height;
    const BSplineSheet front = quad_sheet({-xa, -ya, z0}, {xa, -ya, z0}, {-xa, -ya, h}, {xa, -ya, h}, 4, 2);
    const BSplineSheet left = quad_sheet({xa, -ya, z0}, {xa, ya, z0}, {xa, -ya, h}, {xa, ya, h}, 4, 2);
    const PartId af = b.sheet("apron.front", front, 0.02);
    const PartId ab = b.sheet("apron.back", detail::mapped_sheet(front, reflection(Vec3::Zero(), Vec3::UnitY())), 0.02);
    const PartId al = b.sheet("apron.side.left", left, 0.02);
    const PartId ar = b.sheet("apron.side.right", detail::mapped_sheet(left, reflection(Vec3::Zero(), Vec3::UnitX())), 0.02);
    for (PartId a : {af, ab, al, ar}) b.attach(top, a, {0.5, 1}, true);
    b.group({af, ab}, SymmetryKind::Reflection);
    b.group({al, ar}, SymmetryKind::Reflection);
  }
  return b.finish(options, rng);
}

}  // namespace topomorph
