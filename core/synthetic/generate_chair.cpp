// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: procedural chairs (thesis §3.6, "chairs"). Front is −y, left is +x (the sitter's).
#include <cmath>
#include <numbers>

#include "core/synthetic/generators.h"
#include "core/synthetic/shape_builder.h"
#include "core/synthetic/spline_shapes.h"

namespace topomorph {

using detail::mirror_x;
using detail::mirror_y;
using detail::ShapeBuilder;

GeneratedShape generate_chair(const ShapeOptions& options, std::uint64_t seed) {
  Rng rng(seed);
  ShapeBuilder b("chair");
  // Every design choice is drawn first, in a fixed order, so the exact and noisy variants agree.
  const double w = rng.uniform(0.40, 0.52), d = rng.uniform(0.38, 0.50), h = rng.uniform(0.42, 0.48);
  const double seat_thickness = rng.uniform(0.025, 0.045);
  const int base = rng.uniform_int(0, 2);        // 0 four legs, 1 swivel, 2 sled
  const int back_style = rng.uniform_int(0, 2);  // 0 panel, 1 bars + rail, 2 slats
  const int arms = rng.uniform_int(0, 2);        // 0 none, 1 on the seat, 2 seat to back
  const bool panel_on_posts = rng.chance(0.5);
  const bool stretchers = rng.chance(0.5);
  const double leg_radius = rng.uniform(0.012, 0.02);
  const double splay = rng.chance(0.4) ? rng.uniform(0.01, 0.04) : 0.0;
  const double back_height = rng.uniform(0.35, 0.5);
  const double tilt = rng.uniform(5.0, 15.0) * std::numbers::pi / 180.0;
  const int bar_count = rng.uniform_int(2, 6);
  const double stretcher_z = rng.uniform(0.12, 0.22);
  const int feet = rng.uniform_int(4, 5);
  const double feet_phase = rng.uniform(0.0, 2.0 * std::numbers::pi / feet);
  const double arm_height = rng.uniform(0.18, 0.25);
  const double panel_from = rng.uniform(0.35, 0.55);
  const std::size_t seat_controls = rng.chance(0.5) ? 4 : 5;

  const double inset = 0.03;
  const double xp = w / 2 - inset, yp = d / 2 - inset;  // leg / post positions
  const PartId seat =
      b.sheet("seat", flat_sheet({-w / 2, -d / 2, h}, {w, 0, 0}, {0, d, 0}, seat_controls, seat_controls), seat_thickness);

  // Base.
  if (base == 0) {
    const Vec3 top_fl{xp, -yp, h}, top_bl{xp, yp, h};
    const BSplineCurve fl = line_curve(top_fl + Vec3(splay, -splay, -h), top_fl, 5);
    const BSplineCurve bl = line_curve(top_bl + Vec3(splay, splay, -h), top_bl, 5);
    const PartId leg_fl = b.curve("leg.front.left", fl, leg_radius);
    const PartId leg_fr = b.curve("leg.front.right", BSplineCurve(mirror_x(fl.controls())), leg_radius);
    const PartId leg_bl = b.curve("leg.back.left", bl, leg_radius);
    const PartId leg_br = b.curve("leg.back.right", BSplineCurve(mirror_x(bl.controls())), leg_radius);
    for (PartId leg : {leg_fl, leg_fr, leg_bl, leg_br}) b.attach(seat, leg, {1, 0});
    b.group({leg_fl, leg_fr}, SymmetryKind::Reflection);
    b.group({leg_bl, leg_br}, SymmetryKind::Reflection);
    if (stretchers) {
      const double t = stretcher_z / h;  // legs are linear in u: point(t) is at height stretcher_z
      const double r = 0.6 * leg_radius;
      const BSplineCurve side = line_curve(b.point(leg_fl, t), b.point(leg_bl, t), 4);
      const BSplineCurve front = line_curve(b.point(leg_fr, t), b.point(leg_fl, t), 4);
      const PartId sl = b.curve("stretcher.side.left", side, r);
      const PartId sr = b.curve("stretcher.side.right", BSplineCurve(mirror_x(side.controls())), r);
      const PartId sf = b.curve("stretcher.front", front, r);
      const PartId sb = b.curve("stretcher.back", BSplineCurve(mirror_y(front.controls())), r);
      b.attach(leg_fl, sl, {0, 0});
      b.attach(leg_bl, sl, {1, 0});
      b.attach(leg_fr, sr, {0, 0});
      b.attach(leg_br, sr, {1, 0});
      b.attach(leg_fr, sf, {0, 0});
      b.attach(leg_fl, sf, {1, 0});
      b.attach(leg_br, sb, {0, 0});
      b.attach(leg_bl, sb, {1, 0});
      b.group({sl, sr}, SymmetryKind::Reflection);
      b.group({sf, sb}, SymmetryKind::Reflection);
    }
  } else if (base == 1) {
    const double hub = 0.12, reach = 0.32;
    const PartId post = b.curve("leg.post", line_curve({0, 0, hub}, {0, 0, h}, 4), 0.025);
    b.attach(seat, post, {1, 0});
    const BSplineCurve foot0 = polyline_curve({{0, 0, hub}, {0.6 * reach, 0, hub - 0.03}, {reach, 0, 0.03}}, 5);
    std::vector<PartId> star;
    for (int k = 0; k < feet; ++k) {
      const double angle = feet_phase + 2.0 * std::numbers::pi * k / feet;
      const PartId foot = b.curve("leg.foot", detail::mapped_curve(foot0, rotation(Vec3::Zero(), Vec3::UnitZ(), angle)), 0.016);
      b.attach(post, foot, {0, 0});
      star.push_back(foot);
    }
    b.group(star, SymmetryKind::Rotation);
  } else {
    const double xr = xp;
    const BSplineCurve runner = polyline_curve({{xr, -yp, h}, {xr, -yp - 0.04, 0.0}, {xr, yp + 0.02, 0.0}, {xr, yp, h}}, 10);
    const PartId left = b.curve("leg.runner.left", runner, leg_radius);
    const PartId right = b.curve("leg.runner.right", BSplineCurve(mirror_x(runner.controls())), leg_radius);
    for (PartId p : {left, right}) {
      b.attach(seat, p, {0, 0});
      b.attach(seat, p, {1, 0});
    }
    b.group({left, right}, SymmetryKind::Reflection);
  }

  // Back: two posts rising from the rear corners (tilted back), except a panel straight off the seat.
  const bool posts = !(back_style == 0 && !panel_on_posts);
  const Vec3 rise(0, back_height * std::tan(tilt), back_height);
  PartId post_l{}, post_r{}, panel{};
  if (posts) {
    const BSplineCurve pl = line_curve({xp, yp, h}, Vec3(xp, yp, h) + rise, 4);
    post_l = b.curve("back.post.left", pl, leg_radius);
    post_r = b.curve("back.post.right", BSplineCurve(mirror_x(pl.controls())), leg_radius);
    b.attach(seat, post_l, {0, 0});
    b.attach(seat, post_r, {0, 0});
    b.group({post_l, post_r}, SymmetryKind::Reflection);
  }
  const auto on_post = [&](double side, double a) -> Vec3 { return Vec3(side * xp, yp, h) + a * rise; };
  if (back_style == 0) {
    if (posts) {
      panel = b.sheet("back.panel",
                      quad_sheet(on_post(-1, panel_from), on_post(1, panel_from), on_post(-1, 1), on_post(1, 1), 4, 4), 0.02);
      b.attach(post_r, panel, {0, 0.5});
      b.attach(post_l, panel, {1, 0.5});
    } else {
      const Vec3 r0(-w / 2 + 0.01, d / 2 - 0.01, h), l0(w / 2 - 0.01, d / 2 - 0.01, h);
      panel = b.sheet("back.panel", quad_sheet(r0, l0, r0 + rise, l0 + rise, 4, 4), 0.02);
      b.attach(seat, panel, {0.5, 0}, true);
    }
  } else if (back_style == 1) {
    const double a = 0.95;
    const PartId rail = b.curve("back.rail", line_curve(on_post(-1, a), on_post(1, a), 4), 0.8 * leg_radius);
    b.attach(post_r, rail, {0, 0});
    b.attach(post_l, rail, {1, 0});
    std::vector<PartId> bars;
    for (int i = 0; i < bar_count; ++i) {
      const double t = (i + 1.0) / (bar_count + 1.0);
      const Vec3 top = b.point(rail, t);
      const Vec3 bottom(top.x(), yp, h);
      const PartId bar = b.curve("back.bar", line_curve(bottom, top, 4), 0.008);
      b.attach(seat, bar, {0, 0});
      b.attach(rail, bar, {1, 0});
      bars.push_back(bar);
    }
    b.group(bars, bar_count == 2 ? SymmetryKind::Reflection : SymmetryKind::Translation);
  } else {
    const double lo = 0.45, hi = 0.92;
    const double spacing = bar_count > 1 ? (hi - lo) / (bar_count - 1) : 0.0;
    const double half = std::min(0.03 / back_height, 0.3 * spacing);
    std::vector<PartId> slats;
    for (int i = 0; i < bar_count; ++i) {
      const double a = lo + spacing * i;
      const PartId slat = b.sheet(
          "back.slat", quad_sheet(on_post(-1, a - half), on_post(1, a - half), on_post(-1, a + half), on_post(1, a + half), 4, 4),
          0.015);
      b.attach(post_r, slat, {0, 0.5});
      b.attach(post_l, slat, {1, 0.5});
      slats.push_back(slat);
    }
    b.group(slats, bar_count == 2 ? SymmetryKind::Reflection : SymmetryKind::Translation);
  }

  // Armrests.
  if (arms != 0) {
    const double z = h + arm_height;
    const Vec3 front_foot(xp, -d / 2 + 0.06, h), front_top(xp, -d / 2 + 0.04, z);
    BSplineCurve arm;
    PartId end_on = seat;
    if (arms == 1) {
      arm = polyline_curve({front_foot, front_top, {xp, d / 2 - 0.14, z}, {xp, d / 2 - 0.12, h}}, 8);
    } else {
      Vec3 end;
      if (posts) {
        end = on_post(1, arm_height / back_height);
        end_on = post_l;
      } else {
        const Vec3 r0(-w / 2 + 0.01, d / 2 - 0.01, h);
        end = r0 + ((xp - r0.x()) / (w - 0.02)) * Vec3(w - 0.02, 0, 0) + (arm_height / back_height) * rise;
        end_on = panel;
      }
      arm = polyline_curve({front_foot, front_top, end}, 7);
    }
    const PartId al = b.curve("arm.left", arm, 0.014);
    const PartId ar = b.curve("arm.right", BSplineCurve(mirror_x(arm.controls())), 0.014);
    b.attach(seat, al, {0, 0});
    b.attach(seat, ar, {0, 0});
    if (arms == 1) {
      b.attach(seat, al, {1, 0});
      b.attach(seat, ar, {1, 0});
    } else if (posts) {
      b.attach(post_l, al, {1, 0});
      b.attach(post_r, ar, {1, 0});
    } else {
      b.attach(panel, al, {1, 0});
      b.attach(panel, ar, {1, 0});
    }
    b.group({al, ar}, SymmetryKind::Reflection);
  }
  return b.finish(options, rng);
}

}  // namespace topomorph
