// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: procedural airplanes (thesis §3.6, "airplanes"), at full scale. The nose is +x, the
// left wing +y (the pilot's left).
#include <cmath>
#include <numbers>

#include "core/synthetic/generators.h"
#include "core/synthetic/shape_builder.h"
#include "core/synthetic/spline_shapes.h"

namespace topomorph {

using detail::mapped_sheet;
using detail::mirror_y;
using detail::ShapeBuilder;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Surface {
  double span = 10;     // root → tip, metres (one side)
  double root = 3;      // root chord
  double taper = 0.5;   // tip chord / root chord
  double sweep = 0;     // leading-edge sweep, radians
  double dihedral = 0;  // radians from the x-y plane (for a fin: from vertical is 90° − this)
};

// A flat trapezoid (u root → tip, v leading → trailing edge) whose root leading edge is at `root_le`,
// spreading towards +y tilted up by the dihedral (a fin: dihedral 90°).
BSplineSheet surface(const Vec3& root_le, const Surface& s) {
  const Vec3 out(0, s.span * std::cos(s.dihedral), s.span * std::sin(s.dihedral));
  const Vec3 tip_le = root_le + out + Vec3(-s.span * std::tan(s.sweep), 0, 0);
  return quad_sheet(root_le, tip_le, root_le - Vec3(s.root, 0, 0), tip_le - Vec3(s.taper * s.root, 0, 0), 4, 4);
}

// A left / right pair of surfaces whose roots snap onto `body`; returns (left, right).
std::pair<PartId, PartId> add_pair(ShapeBuilder& b, PartId body, const std::string& label, const BSplineSheet& left,
                                   double thickness) {
  const PartId l = b.sheet(label + ".left", left, thickness);
  const PartId r = b.sheet(label + ".right", mapped_sheet(left, reflection(Vec3::Zero(), Vec3::UnitY())), thickness);
  b.attach(body, l, {0, 0.5});
  b.attach(body, r, {0, 0.5});
  b.group({l, r}, SymmetryKind::Reflection);
  return {l, r};
}

}  // namespace

GeneratedShape generate_airplane(const ShapeOptions& options, std::uint64_t seed) {
  Rng rng(seed);
  ShapeBuilder b("airplane");
  const double length = rng.uniform(12.0, 40.0);
  const double radius = length * rng.uniform(0.045, 0.06);
  const double fins_draw = rng.uniform();
  const int fins = fins_draw < 0.15 ? 1 : (fins_draw < 0.35 ? 2 : 3);
  const double engines_draw = rng.uniform();
  int engines = engines_draw < 0.3 ? 0 : (engines_draw < 0.75 ? 2 : 4);
  if (engines == 4 && length < 22.0) engines = 2;
  const bool rear_engines = engines == 2 && rng.chance(0.35);
  const bool canards = rng.chance(0.25);
  const bool t_tail = fins == 3 && rng.chance(0.3);
  const bool swept = fins == 1 || rng.chance(0.6);
  Surface wing{.span = 0.5 * length * rng.uniform(0.85, 1.15),
               .root = length * rng.uniform(0.12, 0.18),
               .taper = rng.uniform(0.25, 0.6),
               .sweep = rng.uniform(swept ? 20.0 : 0.0, swept ? 35.0 : 4.0) * kDeg,
               .dihedral = rng.uniform(0.0, 6.0) * kDeg};
  if (fins == 1) {  // a tailless delta
    wing.span *= 0.75;
    wing.root = length * rng.uniform(0.4, 0.5);
    wing.taper = rng.uniform(0.08, 0.15);
    wing.sweep = rng.uniform(50.0, 60.0) * kDeg;
  }
  const double wing_x = length * rng.uniform(-0.05, 0.1);
  const double fin_height = length * rng.uniform(0.12, 0.18), fin_chord = length * rng.uniform(0.12, 0.16);
  const double fin_sweep = rng.uniform(30.0, 45.0) * kDeg, vee = rng.uniform(30.0, 45.0) * kDeg;
  const double stab_span = wing.span * rng.uniform(0.3, 0.4), stab_chord = length * rng.uniform(0.07, 0.1);
  const double nacelle_length = length * rng.uniform(0.12, 0.16), nacelle_radius = radius * rng.uniform(0.35, 0.45);

  // Fuselage axis at gear height, rising towards the tail and dropping slightly to the nose.
  const double z = 1.8 * radius, hl = length / 2;
  const PartId body = b.curve(
      "fuselage",
      polyline_curve({{-hl, 0, z + 0.5 * radius}, {-0.3 * length, 0, z}, {0.4 * length, 0, z}, {hl, 0, z - 0.15 * radius}}, 8),
      radius, 0.12);  // rounded nose and tail cone
  const auto on_body = [&](double x) -> Vec3 { return b.point(body, b.part(body).curve().closest_parameter({x, 0, z})); };

  // Main wings: the root leading edge on the axis, the quarter chord at wing_x.
  const Vec3 root_le = on_body(wing_x + wing.root / 4);
  const BSplineSheet wing_left = surface({wing_x + wing.root / 4, 0, root_le.z()}, wing);
  const auto [wl, wr] = add_pair(b, body, "wing.main", wing_left, 0.1 * wing.root);
  if (canards) {
    const Surface c{.span = 0.3 * wing.span, .root = 0.06 * length, .taper = 0.5, .sweep = wing.sweep, .dihedral = 0};
    const double x = 0.33 * length;
    add_pair(b, body, "wing.canard", surface({x, 0, on_body(x).z()}, c), 0.1 * c.root);
  }

  // Tail.
  const double tail_le = -hl + 1.05 * fin_chord + 0.05 * length;
  const Vec3 tail_root = on_body(tail_le - fin_chord / 2);
  const Vec3 fin_root(tail_le, 0, tail_root.z());
  const Surface fin{.span = fin_height, .root = fin_chord, .taper = 0.45, .sweep = fin_sweep, .dihedral = 90 * kDeg};
  if (fins == 2) {
    add_pair(b, body, "tail.fin",
             surface(fin_root, {.span = fin_height, .root = fin_chord, .taper = 0.45, .sweep = fin_sweep, .dihedral = vee}),
             0.08 * fin_chord);
  } else {
    const PartId f = b.sheet("tail.fin", surface(fin_root, fin), 0.08 * fin_chord);
    b.attach(body, f, {0, 0.5});
    if (fins == 3) {
      const Surface stab{.span = stab_span, .root = stab_chord, .taper = 0.5, .sweep = 0.8 * fin_sweep, .dihedral = 3 * kDeg};
      if (t_tail) {
        // On top of the fin: the root's middle at the fin's tip chord.
        const Vec3 at = b.point(f, 0.97, 0.5);
        add_pair(b, f, "tail.stabilizer", surface(at + Vec3(stab_chord / 2, 0, 0), stab), 0.08 * stab_chord);
      } else {
        const double x = -hl + 0.05 * length + stab_chord;
        add_pair(b, body, "tail.stabilizer", surface({x, 0, on_body(x - stab_chord / 2).z()}, stab), 0.08 * stab_chord);
      }
    }
  }

  // Engines: nacelles (fixed) hung on pylons from the wing or the rear fuselage.
  const auto add_engine_pair = [&](const std::string& suffix, const Vec3& nacelle_centre, PartId mount_left,
                                   const Vec3& mount_point) {
    const BSplineCurve nacelle =
        line_curve(nacelle_centre - Vec3(nacelle_length / 2, 0, 0), nacelle_centre + Vec3(nacelle_length / 2, 0, 0), 4);
    const PartId nl = b.curve("engine.left" + suffix, nacelle, nacelle_radius, 0.2);
    const PartId nr = b.curve("engine.right" + suffix, BSplineCurve(mirror_y(nacelle.controls())), nacelle_radius, 0.2);
    const BSplineCurve pylon = line_curve(mount_point, b.point(nl, 0.6), 4);
    const PartId pl = b.curve("pylon.left" + suffix, pylon, 0.15 * nacelle_radius);
    const PartId pr = b.curve("pylon.right" + suffix, BSplineCurve(mirror_y(pylon.controls())), 0.15 * nacelle_radius);
    b.attach(mount_left, pl, {0, 0});
    b.attach(mount_left == body ? body : wr, pr, {0, 0});
    b.attach(nl, pl, {1, 0});
    b.attach(nr, pr, {1, 0});
    b.group({nl, nr}, SymmetryKind::Reflection);
    b.group({pl, pr}, SymmetryKind::Reflection);
  };
  const auto under_wing = [&](const std::string& suffix, double station) {
    const Vec3 w = b.point(wl, station, 0.25);
    add_engine_pair(suffix, w + Vec3(0.3 * nacelle_length, 0, -1.4 * nacelle_radius), wl, w);
  };
  if (engines == 2 && rear_engines) {
    const double x = -0.3 * length;
    const Vec3 mount = on_body(x);
    add_engine_pair("", mount + Vec3(0, radius + 1.3 * nacelle_radius, 0.3 * radius), body, mount);
  } else if (engines == 2) {
    under_wing("", 0.33);
  } else if (engines == 4) {
    under_wing(".inner", 0.3);
    under_wing(".outer", 0.6);
  }
  return b.finish(options, rng);
}

}  // namespace topomorph
