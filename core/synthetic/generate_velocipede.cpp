// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: procedural bicycles and tricycles (thesis §3.6, "velocipedes"). Forward is +x, left +y.
#include <cmath>
#include <numbers>

#include "core/synthetic/generators.h"
#include "core/synthetic/shape_builder.h"
#include "core/synthetic/spline_shapes.h"

namespace topomorph {

using detail::mirror_y;
using detail::ShapeBuilder;

namespace {

constexpr double kPi = std::numbers::pi;

struct WheelDesign {
  bool spokes = true;
  int spoke_count = 12;
  double spoke_phase = 0.0;
  double tyre = 0.02;  // rim tube radius, metres
};

struct Wheel {
  PartId rim, hub;
  std::vector<PartId> spokes;
  PartId disc;
};

// A wheel in the x-z plane through `centre` (rim radius r) with a hub along y of half-length `half`.
// Spoked: hub and rim are fixed, spokes snap to both. Disc: the disc is fixed, hub and rim snap to it.
Wheel add_wheel(ShapeBuilder& b, const std::string& label, const Vec3& centre, double r, double half, const WheelDesign& design) {
  Wheel w;
  // The rim starts at the bottom; 24 controls interpolate the circle to well under a millimetre.
  w.rim = b.curve(label + ".rim",
                  curve_through(
                      [&](double u) -> Vec3 {
                        const double a = -kPi / 2 + 2 * kPi * u;
                        return centre + r * Vec3(std::cos(a), 0, std::sin(a));
                      },
                      24),
                  design.tyre);
  w.hub = b.curve(label + ".hub", line_curve(centre - Vec3(0, half, 0), centre + Vec3(0, half, 0), 6), 0.022);
  if (design.spokes) {
    const BSplineCurve spoke0 =
        line_curve(centre, centre + (r - 0.002) * Vec3(std::cos(design.spoke_phase), 0, std::sin(design.spoke_phase)), 4);
    for (int k = 0; k < design.spoke_count; ++k) {
      const PartId s =
          b.curve(label + ".spoke",
                  detail::mapped_curve(spoke0, rotation(centre, Vec3::UnitY(), 2 * kPi * k / design.spoke_count)), 0.0015);
      b.attach(w.hub, s, {0, 0});
      b.attach(w.rim, s, {1, 0});
      w.spokes.push_back(s);
    }
    b.group(w.spokes, SymmetryKind::Rotation);
  } else {
    const double beta = 0.95;  // the square mapped to a disc; corners stay regular, hidden by the tyre
    w.disc = b.sheet(label + ".disc",
                     sheet_through(
                         [&](double u, double v) -> Vec3 {
                           const double s = 2 * u - 1, t = 2 * v - 1;
                           return centre + r * Vec3(s * std::sqrt(1 - beta * t * t / 2), 0, t * std::sqrt(1 - beta * s * s / 2));
                         },
                         5, 5),
                     0.012);
    b.attach(w.disc, w.hub, {0.5, 0});
    b.attach(w.disc, w.rim, {0.5, 0});  // the rim's top meets the disc's edge at (0.5, 1)
  }
  return w;
}

}  // namespace

GeneratedShape generate_velocipede(const ShapeOptions& options, std::uint64_t seed) {
  Rng rng(seed);
  ShapeBuilder b("velocipede");
  const bool tricycle = rng.chance(0.4);
  const int frame_style = rng.uniform_int(0, 2);  // bicycle: 0 diamond, 1 step-through, 2 single beam
  const bool kids_drive = rng.chance(0.6);        // tricycle: pedals on the front hub
  WheelDesign wheel{.spokes = rng.chance(0.6),
                    .spoke_count = 2 * rng.uniform_int(4, 8),
                    .spoke_phase = rng.uniform(0.0, kPi / 4),
                    .tyre = rng.uniform(0.015, 0.025)};
  const bool drop_bar = rng.chance(0.4);
  const double crank_angle = rng.uniform(0.0, 2 * kPi);
  const double r_front = tricycle ? rng.uniform(0.22, 0.3) : rng.uniform(0.31, 0.35);
  const double r_rear = tricycle ? rng.uniform(0.15, 0.22) : r_front;
  const double wheelbase = tricycle ? rng.uniform(0.65, 0.85) : rng.uniform(0.95, 1.1);
  const double track = rng.uniform(0.28, 0.4);
  const double head_angle = rng.uniform(70.0, 74.0) * kPi / 180, seat_angle = rng.uniform(71.0, 75.0) * kPi / 180;
  const double seat_tube_length = tricycle ? rng.uniform(0.25, 0.35) : rng.uniform(0.48, 0.58);
  const double post_length = rng.uniform(0.1, 0.22), head_length = rng.uniform(0.12, 0.18);
  const double tube = rng.uniform(0.014, 0.02);

  const double xr = -wheelbase / 2, xf = wheelbase / 2;
  const Vec3 front_centre(xf, 0, r_front);
  const double hub_half = 0.05, rear_half = 0.065;

  // Wheels first: their hubs and rims (or discs) are what the frame snaps onto.
  const Wheel front = add_wheel(b, "wheel.front", front_centre, r_front, hub_half, wheel);
  PartId rear_hub, axle;
  Vec3 rear_point;  // where the frame meets the rear: the hub (bicycle) or the axle's middle (tricycle)
  if (!tricycle) {
    const Wheel rear = add_wheel(b, "wheel.rear", {xr, 0, r_rear}, r_rear, rear_half, wheel);
    rear_hub = rear.hub;
    rear_point = {xr, 0, r_rear};
  } else {
    const Wheel left = add_wheel(b, "wheel.rear.left", {xr, track / 2, r_rear}, r_rear, 0.04, wheel);
    WheelDesign mirrored = wheel;
    const Wheel right = add_wheel(b, "wheel.rear.right", {xr, -track / 2, r_rear}, r_rear, 0.04, mirrored);
    b.group({left.rim, right.rim}, SymmetryKind::Reflection);
    b.group({left.hub, right.hub}, SymmetryKind::Reflection);
    if (!wheel.spokes) b.group({left.disc, right.disc}, SymmetryKind::Reflection);
    axle = b.curve("frame.axle", line_curve({xr, -track / 2, r_rear}, {xr, track / 2, r_rear}, 4), 0.015);
    b.attach(right.hub, axle, {0, 0});
    b.attach(left.hub, axle, {1, 0});
    rear_point = {xr, 0, r_rear};
  }

  // Steering: head tube on the steering axis, fork blades down to the front hub's ends.
  const Vec3 down_axis(std::cos(head_angle), 0, -std::sin(head_angle));  // along the steerer, downwards
  const double fork_length = r_front + 0.06;
  const Vec3 head_bottom = front_centre - fork_length * down_axis, head_top = head_bottom - head_length * down_axis;
  const PartId head = b.curve("frame.tube.head", line_curve(head_top, head_bottom, 4), 0.02);
  const BSplineCurve blade = polyline_curve(
      {head_bottom, head_bottom + 0.08 * down_axis + Vec3(0, hub_half, 0), front_centre + Vec3(0, hub_half, 0)}, 5);
  const PartId fork_l = b.curve("fork.left", blade, 0.012);
  const PartId fork_r = b.curve("fork.right", BSplineCurve(mirror_y(blade.controls())), 0.012);
  for (PartId f : {fork_l, fork_r}) b.attach(head, f, {0, 0});
  b.attach(front.hub, fork_l, {1, 0});
  b.attach(front.hub, fork_r, {1, 0});
  b.group({fork_l, fork_r}, SymmetryKind::Reflection);

  // Handlebar (fixed) and the stem that joins it to the head tube.
  const Vec3 stem_end = head_top - 0.06 * down_axis.z() * Vec3::UnitZ() + Vec3(0.07, 0, 0.05);
  const double sx = stem_end.x(), sz = stem_end.z();
  const BSplineCurve bar =
      drop_bar ? polyline_curve({{sx - 0.08, -0.21, sz - 0.13},
                                 {sx + 0.05, -0.21, sz - 0.11},
                                 {sx + 0.06, -0.2, sz - 0.01},
                                 {sx, -0.12, sz},
                                 {sx, 0.12, sz},
                                 {sx + 0.06, 0.2, sz - 0.01},
                                 {sx + 0.05, 0.21, sz - 0.11},
                                 {sx - 0.08, 0.21, sz - 0.13}},
                                14)
               : polyline_curve({{sx - 0.06, -0.3, sz + 0.04}, {sx, -0.14, sz}, {sx, 0.14, sz}, {sx - 0.06, 0.3, sz + 0.04}}, 9);
  const PartId handlebar = b.curve("handlebar.bar", bar, 0.012);
  const PartId stem = b.curve("handlebar.stem", line_curve(head_top, b.point(handlebar, 0.5), 4), 0.014);
  b.attach(head, stem, {0, 0});
  b.attach(handlebar, stem, {1, 0});

  // Frame.
  const Vec3 seat_dir(-std::cos(seat_angle), 0, std::sin(seat_angle));
  PartId seat_tube;
  Vec3 bb;  // bottom bracket: where the cranks start (tricycles with kids' drive: unused)
  if (!tricycle) {
    bb = Vec3(xr + rng.uniform(0.41, 0.45), 0, r_rear - 0.07);
    seat_tube = b.curve("frame.tube.seat", line_curve(bb, bb + seat_tube_length * seat_dir, 5), tube);
    const double u_top = 0.15, u_low = frame_style == 1 ? 0.6 : 0.85;
    if (frame_style == 0) {
      const PartId top = b.curve("frame.tube.top", line_curve(b.point(head, u_top), b.point(seat_tube, 0.95), 4), tube);
      b.attach(head, top, {0, 0});
      b.attach(seat_tube, top, {1, 0});
    }
    if (frame_style == 2) {
      const PartId main = b.curve("frame.tube.main", line_curve(b.point(head, 0.5), b.point(seat_tube, 0.6), 4), 1.2 * tube);
      b.attach(head, main, {0, 0});
      b.attach(seat_tube, main, {1, 0});
    } else {
      const Vec3 from = b.point(head, u_low);
      const BSplineCurve down =
          frame_style == 1 ? polyline_curve({from, Vec3(0.5 * (from.x() + bb.x()), 0, bb.z() + 0.08), b.point(seat_tube, 0.1)}, 6)
                           : line_curve(from, bb, 4);
      const PartId dt = b.curve("frame.tube.down", down, 1.2 * tube);
      b.attach(head, dt, {0, 0});
      b.attach(seat_tube, dt, {1, 0});
    }
    // Stays: from the seat tube (top and bottom bracket) out to the rear hub's ends.
    const BSplineCurve chain = polyline_curve({bb, bb + Vec3(-0.08, 0.035, 0), rear_point + Vec3(0, rear_half, 0)}, 5);
    const BSplineCurve seat_stay = polyline_curve({b.point(seat_tube, 0.93), rear_point + Vec3(0, rear_half, 0)}, 4);
    const PartId cl = b.curve("frame.stay.chain.left", chain, 0.65 * tube),
                 cr = b.curve("frame.stay.chain.right", BSplineCurve(mirror_y(chain.controls())), 0.65 * tube);
    const PartId sl = b.curve("frame.stay.seat.left", seat_stay, 0.6 * tube),
                 sr = b.curve("frame.stay.seat.right", BSplineCurve(mirror_y(seat_stay.controls())), 0.6 * tube);
    b.attach(seat_tube, cl, {0, 0});
    b.attach(seat_tube, cr, {0, 0});
    b.attach(seat_tube, sl, {0, 0});
    b.attach(seat_tube, sr, {0, 0});
    for (PartId p : {cl, cr, sl, sr}) b.attach(rear_hub, p, {1, 0});
    b.group({cl, cr}, SymmetryKind::Reflection);
    b.group({sl, sr}, SymmetryKind::Reflection);
  } else {
    // One low beam from the head tube to the middle of the rear axle; a seat tube rises from it.
    const Vec3 from = b.point(head, 0.6);
    const PartId main =
        b.curve("frame.tube.main", polyline_curve({from, Vec3(0.2 * xr, 0, std::min(from.z(), r_rear + 0.12)), rear_point}, 6),
                1.4 * tube);
    b.attach(head, main, {0, 0});
    b.attach(axle, main, {1, 0});
    const Vec3 foot = b.point(main, 0.7);
    seat_tube = b.curve("frame.tube.seat", line_curve(foot, foot + seat_tube_length * seat_dir, 4), tube);
    b.attach(main, seat_tube, {0, 0});
    bb = foot;
  }

  // Saddle (fixed) on its post.
  const Vec3 post_top = b.point(seat_tube, 1.0) + post_length * seat_dir;
  const double px = post_top.x(), pz = post_top.z();
  const PartId saddle = b.sheet(
      "seat.saddle",
      quad_sheet({px - 0.1, -0.08, pz}, {px + 0.16, -0.025, pz}, {px - 0.1, 0.08, pz}, {px + 0.16, 0.025, pz}, 4, 3), 0.04);
  const PartId post = b.curve("seat.post", line_curve(b.point(seat_tube, 1.0), post_top, 4), 0.8 * tube);
  b.attach(seat_tube, post, {0, 0});
  b.attach(saddle, post, {1, 0});

  // Cranks (point-symmetric, so no group) and pedals, at the bottom bracket or the front hub.
  const bool on_hub = tricycle && kids_drive;
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;  // left, right
    const double a = crank_angle + (side == 0 ? 0.0 : kPi);
    const Vec3 start = on_hub ? Vec3(front_centre + Vec3(0, s * hub_half, 0)) : bb;
    const double arm = on_hub ? 0.1 : 0.17;
    const Vec3 end = start + Vec3(0, s * (on_hub ? 0.03 : 0.08), 0) + arm * Vec3(std::cos(a), 0, std::sin(a));
    const PartId pedal = b.sheet(side == 0 ? "pedal.left" : "pedal.right",
                                 flat_sheet(end + Vec3(-0.05, -0.035, 0), {0.1, 0, 0}, {0, 0.07, 0}, 3, 3), 0.02);
    const PartId crank = b.curve(side == 0 ? "crank.left" : "crank.right",
                                 polyline_curve({start, start + Vec3(0, s * (on_hub ? 0.02 : 0.07), 0), end}, 4), 0.012);
    b.attach(on_hub ? front.hub : seat_tube, crank, {0, 0});
    b.attach(pedal, crank, {1, 0});
  }
  return b.finish(options, rng);
}

}  // namespace topomorph
