// SPDX-License-Identifier: GPL-3.0-or-later
// Tube and plate meshes are closed, consistently oriented and of the expected volume; the spline
// helpers reproduce lines and planes exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "core/geometry/bspline_basis.h"
#include "core/synthetic/plate_mesh.h"
#include "core/synthetic/spline_shapes.h"
#include "core/synthetic/tube_mesh.h"
#include "tests/core/synthetic/mesh_checks.h"

namespace topomorph {
namespace {

TEST(SplineShapes, GrevilleAbscissaeReproduceLines) {
  for (std::size_t n : {1u, 2u, 3u, 4u, 5u, 9u}) {
    const std::vector<double> g = greville_abscissae(n);
    ASSERT_EQ(g.size(), n);
    if (n > 1) {
      EXPECT_EQ(g.front(), 0.0);
      EXPECT_EQ(g.back(), 1.0);
    }
    const BSplineCurve line = line_curve({0, 0, 0}, {1, 2, 3}, n);
    if (n == 1) continue;
    for (double u : {0.0, 0.13, 0.5, 0.77, 1.0})
      EXPECT_LT((line.point(u) - Vec3(u, 2 * u, 3 * u)).norm(), 1e-12) << n << " " << u;
  }
}

TEST(SplineShapes, FlatSheetIsExactlyItsParallelogram) {
  const BSplineSheet s = flat_sheet({1, 2, 3}, {2, 0, 0}, {0, 1, 0}, 5, 4);
  for (const Vec3& c : s.controls()) EXPECT_EQ(c.z(), 3.0);
  EXPECT_LT((s.point(0.3, 0.8) - Vec3(1.6, 2.8, 3)).norm(), 1e-12);
}

TEST(SplineShapes, CurveThroughInterpolatesACircle) {
  const BSplineCurve rim = curve_through(
      [](double u) -> Vec3 {
        return {std::cos(2 * std::numbers::pi * u), std::sin(2 * std::numbers::pi * u), 0};
      },
      24);
  for (int i = 0; i <= 100; ++i) EXPECT_NEAR(rim.point(i / 100.0).norm(), 1.0, 2e-3) << i;
}

TEST(TubeMesh, ClosedOutwardAndOfTheCylinderVolume) {
  const double r = 0.02, length = 0.5;
  const TriangleMesh m = tube_mesh(line_curve({0, 0, 0}, {0, 0, length}), {.radius = r, .sides = 24});
  EXPECT_TRUE(testing::is_closed_and_oriented(m));
  // An inscribed 24-gon prism: area factor 24/(2π) sin(2π/24).
  const double expected = 0.5 * 24 * std::sin(2 * std::numbers::pi / 24) * r * r * length;
  EXPECT_NEAR(m.signed_volume(), expected, 1e-9);
}

TEST(TubeMesh, BentAndReversedCurvesStayPositive) {
  const BSplineCurve bend = polyline_curve({{0, 0, 0}, {0.3, 0, 0}, {0.3, 0.3, 0.2}, {0, 0.3, 0.4}}, 9);
  for (const BSplineCurve& c : {bend, BSplineCurve(std::vector<Vec3>(bend.controls().rbegin(), bend.controls().rend()))}) {
    const TriangleMesh m = tube_mesh(c, {.radius = 0.01});
    EXPECT_TRUE(testing::is_closed_and_oriented(m));
    EXPECT_GT(m.signed_volume(), 0.0);
  }
}

TEST(TubeMesh, TaperedEndsAreClosedAndNarrower) {
  const BSplineCurve axis = line_curve({0, 0, 0}, {1, 0, 0});
  const TriangleMesh plain = tube_mesh(axis, {.radius = 0.1, .rings = 40});
  const TriangleMesh round = tube_mesh(axis, {.radius = 0.1, .rings = 40, .end_taper = 0.2, .end_ratio = 0.3});
  EXPECT_TRUE(testing::is_closed_and_oriented(round));
  EXPECT_GT(round.signed_volume(), 0.8 * plain.signed_volume());
  EXPECT_LT(round.signed_volume(), plain.signed_volume());
  // The first ring has the end radius.
  EXPECT_NEAR(round.vertices[0].y() * round.vertices[0].y() + round.vertices[0].z() * round.vertices[0].z(), 0.03 * 0.03, 1e-12);
  EXPECT_THROW((void)tube_mesh(axis, {.radius = 0.1, .end_taper = 0.7}), InvalidInput);
}

TEST(PlateMesh, ClosedOutwardAndOfTheSlabVolume) {
  const BSplineSheet s = flat_sheet({0, 0, 0}, {0.4, 0, 0}, {0, 0.3, 0});
  for (const BSplineSheet& sheet : {s, BSplineSheet(4, 4, mapped(s.controls(), reflection(Vec3::Zero(), Vec3::UnitX())))}) {
    const TriangleMesh m = plate_mesh(sheet, {.thickness = 0.02});
    EXPECT_TRUE(testing::is_closed_and_oriented(m));
    EXPECT_NEAR(m.signed_volume(), 0.4 * 0.3 * 0.02, 1e-10);
  }
}

TEST(PlateMesh, RejectsBadOptions) {
  const BSplineSheet s = flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_THROW((void)plate_mesh(s, {.thickness = 0.0}), InvalidInput);
  EXPECT_THROW((void)tube_mesh(line_curve({0, 0, 0}, {1, 0, 0}), {.radius = -1.0}), InvalidInput);
}

}  // namespace
}  // namespace topomorph
