// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: procedural beds (thesis §3.6, "beds"). The head is +y, the foot end −y; left is +x.
#include <cmath>

#include "core/synthetic/generators.h"
#include "core/synthetic/shape_builder.h"
#include "core/synthetic/spline_shapes.h"

namespace topomorph {

using detail::mirror_x;
using detail::ShapeBuilder;

namespace {

struct BoardDesign {
  bool panel = true;
  double height = 0.5;  // above the base's mid-surface, metres
  int bars = 4;
};

// A headboard (y_end > 0) or footboard (y_end < 0) across the bed's end at the base's level.
void add_board(ShapeBuilder& b, PartId base, const std::string& name, const BoardDesign& design, double half_width, double y_end,
               double z_base) {
  if (design.panel) {
    const PartId panel =
        b.sheet(name + ".panel",
                quad_sheet({-half_width, y_end, z_base}, {half_width, y_end, z_base},
                           {-half_width, y_end, z_base + design.height}, {half_width, y_end, z_base + design.height}, 5, 4),
                0.03);
    b.attach(base, panel, {0.5, 0}, true);
    return;
  }
  const BSplineCurve pl = line_curve({half_width, y_end, z_base}, {half_width, y_end, z_base + design.height}, 4);
  const PartId post_l = b.curve(name + ".post.left", pl, 0.035);
  const PartId post_r = b.curve(name + ".post.right", BSplineCurve(mirror_x(pl.controls())), 0.035);
  b.attach(base, post_l, {0, 0});
  b.attach(base, post_r, {0, 0});
  b.group({post_l, post_r}, SymmetryKind::Reflection);
  const double a = 0.9;
  const PartId rail = b.curve(name + ".rail", line_curve(b.point(post_r, a), b.point(post_l, a), 4), 0.025);
  b.attach(post_r, rail, {0, 0});
  b.attach(post_l, rail, {1, 0});
  std::vector<PartId> bars;
  for (int i = 0; i < design.bars; ++i) {
    const Vec3 top = b.point(rail, (i + 1.0) / (design.bars + 1.0));
    const PartId bar = b.curve(name + ".bar", line_curve({top.x(), y_end, z_base}, top, 4), 0.012);
    b.attach(base, bar, {0, 0});
    b.attach(rail, bar, {1, 0});
    bars.push_back(bar);
  }
  b.group(bars, design.bars == 2 ? SymmetryKind::Reflection : SymmetryKind::Translation);
}

}  // namespace

GeneratedShape generate_bed(const ShapeOptions& options, std::uint64_t seed) {
  Rng rng(seed);
  ShapeBuilder b("bed");
  const double length = rng.uniform(1.95, 2.15);
  const bool wide = rng.chance(0.5);
  const double width = wide ? rng.uniform(1.4, 1.8) : rng.uniform(0.9, 1.0);
  const double thickness = rng.uniform(0.18, 0.3);
  const double z_base = rng.uniform(0.12, 0.22) + thickness / 2;  // mid-surface of the base block
  const bool six_legs = wide && rng.chance(0.5);
  const double leg_radius = rng.uniform(0.025, 0.04);
  BoardDesign head{.panel = rng.chance(0.5), .height = rng.uniform(0.5, 0.9), .bars = rng.uniform_int(3, 8)};
  const bool has_foot = rng.chance(0.5);
  BoardDesign foot{.panel = rng.chance(0.5), .height = rng.uniform(0.2, 0.45), .bars = rng.uniform_int(3, 8)};
  const bool side_rails = rng.chance(0.5);

  const double hw = width / 2, hl = length / 2;
  const PartId base = b.sheet("base", flat_sheet({-hw, -hl, z_base}, {width, 0, 0}, {0, length, 0}, 4, 5), thickness);

  // Legs under the base block, inset from its corners.
  const double xi = hw - 0.06, yi = hl - 0.06;
  const auto leg_pair = [&](const std::string& where, double y) {
    const BSplineCurve l = line_curve({xi, y, 0}, {xi, y, z_base}, 4);
    const PartId left = b.curve("leg." + where + ".left", l, leg_radius);
    const PartId right = b.curve("leg." + where + ".right", BSplineCurve(mirror_x(l.controls())), leg_radius);
    b.attach(base, left, {1, 0});
    b.attach(base, right, {1, 0});
    b.group({left, right}, SymmetryKind::Reflection);
  };
  leg_pair("head", yi);
  if (six_legs) leg_pair("middle", 0.0);
  leg_pair("foot", -yi);

  add_board(b, base, "headboard", head, hw, hl, z_base);
  if (has_foot) add_board(b, base, "footboard", foot, hw, -hl, z_base);

  if (side_rails) {
    // Boards along the long sides, from the base's mid-surface down below the block.
    const double z0 = z_base - thickness / 2 - 0.08;
    const BSplineSheet rail = quad_sheet({hw, -hl, z0}, {hw, hl, z0}, {hw, -hl, z_base}, {hw, hl, z_base}, 5, 2);
    const PartId left = b.sheet("rail.side.left", rail, 0.025);
    const PartId right = b.sheet("rail.side.right", detail::mapped_sheet(rail, reflection(Vec3::Zero(), Vec3::UnitX())), 0.025);
    b.attach(base, left, {0.5, 1}, true);
    b.attach(base, right, {0.5, 1}, true);
    b.group({left, right}, SymmetryKind::Reflection);
  }
  return b.finish(options, rng);
}

}  // namespace topomorph
