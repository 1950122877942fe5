// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/geotopo/fit_geometry.h: the sheet fit does not depend on the (u, v) frame of a
// sheet that looks the same in another frame (a plate and its copy with flipped or swapped (u, v)).
#include "core/geotopo/fit_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/geotopo/beam_search.h"
#include "core/geotopo/energy.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::GraphBuilder;
using testing::line_curve;

/// One of the 8 symmetries of the parameter square: bit 0 flips u, bit 1 flips v, bit 2 swaps them.
struct Frame {
  bool flip_u = false, flip_v = false, transpose = false;
};

Frame frame_of(int sym) { return {(sym & 1) != 0, (sym & 2) != 0, (sym & 4) != 0}; }

/// The same surface in another (u, v) frame: new(i, j) = old control at the mapped index.
std::vector<Vec3> reframed(const std::vector<Vec3>& controls, std::size_t nu, std::size_t nv, Frame f) {
  const std::size_t mu = f.transpose ? nv : nu, mv = f.transpose ? nu : nv;
  std::vector<Vec3> out(mu * mv);
  for (std::size_t i = 0; i < mu; ++i)
    for (std::size_t j = 0; j < mv; ++j) {
      std::size_t a = f.transpose ? j : i, b = f.transpose ? i : j;
      if (f.flip_u) a = nu - 1 - a;
      if (f.flip_v) b = nv - 1 - b;
      out[i * mv + j] = controls[a * nv + b];
    }
  return out;
}

/// Where a parameter point (u, v) of the old frame lies in the reframed sheet.
PartCoord reframed_coord(PartCoord c, Frame f) {
  double u = f.flip_u ? 1.0 - c.u : c.u, v = f.flip_v ? 1.0 - c.v : c.v;
  if (f.transpose) std::swap(u, v);
  return {u, v};
}

/// A plate over the rectangle centre ± half_u·du ± half_v·dv (du, dv unit, orthogonal), nu × nv
/// controls, its middle lifted by `bulge` along du × dv so the fit has a surface to follow.
std::vector<Vec3> plate(const Vec3& centre, const Vec3& du, const Vec3& dv, double half_u, double half_v, std::size_t nu,
                        std::size_t nv, double bulge) {
  const Vec3 n = du.cross(dv);
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < nu; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      const double s = 2.0 * detail::param(i, nu) - 1.0, t = 2.0 * detail::param(j, nv) - 1.0;
      out.push_back(centre + s * half_u * du + t * half_v * dv + bulge * (1.0 - s * s) * (1.0 - t * t) * n);
    }
  return out;
}

Vec3 turned(double degrees, const Vec3& x) {
  const double a = degrees * std::numbers::pi / 180.0;
  return {std::cos(a) * x.x() - std::sin(a) * x.y(), std::sin(a) * x.x() + std::cos(a) * x.y(), x.z()};
}

// Source: a 1.0 × 0.6 m plate, 5 × 4 controls. Target: a 1.2 × 0.5 m plate turned 10° about z,
// shifted and bulged, 6 × 5 controls — a rectangle looks the same after a half turn, so its
// frame's signs are the modeller's choice, not the geometry's.
const std::vector<Vec3> kSource = plate({0, 0, 0.7}, {1, 0, 0}, {0, 1, 0}, 0.5, 0.3, 5, 4, 0.0);
const std::vector<Vec3> kTarget = plate({0.1, -0.05, 0.75}, turned(10, {1, 0, 0}), turned(10, {0, 1, 0}), 0.6, 0.25, 6, 5, 0.04);

std::vector<Vec3> fitted(const std::vector<Vec3>& source, std::size_t nu, std::size_t nv, const std::vector<Vec3>& target,
                         std::size_t mu, std::size_t mv) {
  std::vector<Vec3> out = source;
  detail::fit_sheet(out, nu, nv, target, mu, mv);
  return out;
}

TEST(FitSheetFrame, TargetInAnyOfItsEightFramesGivesTheSameFit) {
  const std::vector<Vec3> reference = fitted(kSource, 5, 4, kTarget, 6, 5);
  // The fit is the target's surface: its corners land on the target's corners, nearest first.
  EXPECT_NEAR((reference.front() - kTarget.front()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((reference.back() - kTarget.back()).norm(), 0.0, 1e-12);
  for (int sym = 1; sym < 8; ++sym) {
    const Frame f = frame_of(sym);
    const std::size_t mu = f.transpose ? 5 : 6, mv = f.transpose ? 6 : 5;
    const std::vector<Vec3> out = fitted(kSource, 5, 4, reframed(kTarget, 6, 5, f), mu, mv);
    double worst = 0.0;
    for (std::size_t k = 0; k < out.size(); ++k) worst = std::max(worst, (out[k] - reference[k]).norm());
    EXPECT_LT(worst, 1e-12) << "target frame " << sym;
  }
}

TEST(FitSheetFrame, SourceInAnotherFrameGetsTheSameSurfaceReindexed) {
  const std::vector<Vec3> reference = fitted(kSource, 5, 4, kTarget, 6, 5);
  for (int sym = 1; sym < 8; ++sym) {
    const Frame f = frame_of(sym);
    const std::size_t nu = f.transpose ? 4 : 5, nv = f.transpose ? 5 : 4;
    const std::vector<Vec3> out = fitted(reframed(kSource, 5, 4, f), nu, nv, kTarget, 6, 5);
    // The reframed source's control k is the original's control at the mapped index, so its fit
    // must be the reference fit at that index: the same surface, only its indices follow the frame.
    const std::vector<Vec3> expected = reframed(reference, 5, 4, f);
    double worst = 0.0;
    for (std::size_t k = 0; k < out.size(); ++k) worst = std::max(worst, (out[k] - expected[k]).norm());
    EXPECT_LT(worst, 1e-12) << "source frame " << sym;
  }
}

TEST(FitSheetFrame, CornerTieIsDecidedByTheWholeGridInEveryFrame) {
  // A square plate with a dent near its (0, 0) corner, and the same plate turned 45° about z: the
  // source's corners lie halfway between the target's, so turning by +45° or by −45° pairs them
  // equally well. Only the grid tells the two apart: one brings the dents together.
  std::vector<Vec3> source = plate({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1.0, 1.0, 5, 5, 0.0);
  source[1 * 5 + 1].z() -= 0.1;
  std::vector<Vec3> target;
  for (const Vec3& p : source) target.push_back(turned(45, p));
  for (int sym = 0; sym < 8; ++sym) {
    const Frame f = frame_of(sym);
    const std::vector<Vec3> out = fitted(source, 5, 5, reframed(target, 5, 5, f), 5, 5);
    EXPECT_NEAR((out[1 * 5 + 1] - target[1 * 5 + 1]).norm(), 0.0, 1e-12) << "target frame " << sym;
    for (std::size_t k = 0; k < out.size(); ++k) EXPECT_NEAR((out[k] - target[k]).norm(), 0.0, 1e-12) << "target frame " << sym;
  }
}

// A plate on four legs; the plate's (u, v) frame and the contacts' coordinates on it follow `f`.
StructureGraph table_of(const std::vector<Vec3>& top, std::size_t nu, std::size_t nv, double half_u, double half_v, double height,
                        Frame f) {
  GraphBuilder b("table");
  const std::size_t mu = f.transpose ? nv : nu, mv = f.transpose ? nu : nv;
  b.add_sheet("top", BSplineSheet(mu, mv, reframed(top, nu, nv, f)));
  const double corner[4][2] = {{0.1, 0.1}, {0.9, 0.1}, {0.9, 0.9}, {0.1, 0.9}};
  for (int k = 0; k < 4; ++k) {
    const double x = (2 * corner[k][0] - 1) * half_u, y = (2 * corner[k][1] - 1) * half_v;
    const std::string leg = "leg" + std::to_string(k);
    b.add_curve(leg, line_curve({x, y, 0}, {x, y, height}, 6));
    b.add_contact("top", leg, reframed_coord({corner[k][0], corner[k][1]}, f), {1, 0});
  }
  return b.build();
}

double top_fit_energy(const StructureGraph& source, const StructureGraph& target) {
  const ShapeSamples s(source, {.normalize = false}), t(target, {.normalize = false});
  EXPECT_EQ(s.groups()[SearchGroupId(0u)].members, std::vector<PartId>{PartId(0u)});
  EXPECT_EQ(t.groups()[SearchGroupId(0u)].members, std::vector<PartId>{PartId(0u)});
  DeformedShape state(s);
  apply_assignment(s, t, {SearchGroupId(0u), SearchGroupId(0u)}, state, true);
  EnergyContext ctx;
  ctx.source = &s;
  ctx.target = &t;
  EnergyScratch scratch;
  return evaluate_energy(ctx, state, scratch).total;
}

TEST(FitSheetFrame, PlateAndItsFlippedCopyGetTheSameEnergy) {
  // The legs stay; the top deforms onto the target's top, stretching the rods to the legs.
  const std::vector<Vec3> source_top = plate({0, 0, 0.7}, {1, 0, 0}, {0, 1, 0}, 0.5, 0.3, 5, 4, 0.0);
  const std::vector<Vec3> target_top = plate({0.05, 0, 0.75}, turned(8, {1, 0, 0}), turned(8, {0, 1, 0}), 0.6, 0.25, 6, 5, 0.0);
  const StructureGraph target = table_of(target_top, 6, 5, 0.6, 0.25, 0.75, {});
  const double reference = top_fit_energy(table_of(source_top, 5, 4, 0.5, 0.3, 0.7, {}), target);
  EXPECT_GT(reference, 1e-4);  // the fit deforms: a zero energy would make the comparisons empty
  for (int sym = 1; sym < 8; ++sym) {
    const Frame f = frame_of(sym);
    EXPECT_NEAR(top_fit_energy(table_of(source_top, 5, 4, 0.5, 0.3, 0.7, f), target), reference, 1e-12) << "source frame " << sym;
    EXPECT_NEAR(top_fit_energy(table_of(source_top, 5, 4, 0.5, 0.3, 0.7, {}), table_of(target_top, 6, 5, 0.6, 0.25, 0.75, f)),
                reference, 1e-12)
        << "target frame " << sym;
  }
}

}  // namespace
}  // namespace topomorph
