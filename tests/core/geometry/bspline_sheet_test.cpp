// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/geometry/bspline_sheet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/common/errors.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::flat_sheet;

TEST(BSplineSheet, PlaneIsReproducedWithAreaAndNormal) {
  const Vec3 o{0.1, 0.2, 0.3}, du{1.5, 0, 0}, dv{0, 0.4, 0.3};
  for (std::size_t n : {2u, 3u, 4u, 8u}) {
    const BSplineSheet s = flat_sheet(o, du, dv, n);
    EXPECT_NEAR(s.area(), du.cross(dv).norm(), 1e-9) << n;
    const Vec3 normal = du.cross(dv).normalized();
    for (double u : {0.0, 0.3, 1.0})
      for (double v : {0.0, 0.6, 1.0}) {
        // Evenly spaced controls keep the sheet in the plane; the parameter is the plane's own
        // coordinate only for Bezier grids (n <= 4), where the Greville abscissae are uniform.
        EXPECT_NEAR((s.point(u, v) - o).dot(normal), 0.0, 1e-12);
        if (n <= 4) {
          EXPECT_LT((s.point(u, v) - (o + u * du + v * dv)).norm(), 1e-12);
        }
        EXPECT_LT((s.frame(u, v).normal - normal).norm(), 1e-9);
      }
  }
}

TEST(BSplineSheet, CornersAreInterpolatedAndSamplingIsUMajor) {
  const BSplineSheet s = flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 4);
  const auto samples = s.sample(6);
  ASSERT_EQ(samples.size(), 36u);
  EXPECT_LT((samples[0] - Vec3(0, 0, 0)).norm(), 1e-12);
  EXPECT_LT((samples[5] - Vec3(0, 1, 0)).norm(), 1e-12);   // i = 0, j = 5
  EXPECT_LT((samples[30] - Vec3(1, 0, 0)).norm(), 1e-12);  // i = 5, j = 0
  EXPECT_LT((samples[35] - Vec3(1, 1, 0)).norm(), 1e-12);
}

TEST(BSplineSheet, CylinderPatchArea) {
  // A quarter cylinder of radius r and height h fitted by many control rows: area = (π/2)·r·h.
  const double r = 0.3, h = 0.8;
  const std::size_t nu = 200, nv = 4;
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < nu; ++i) {
    const double t = 0.5 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(nu - 1);
    for (std::size_t j = 0; j < nv; ++j)
      pts.emplace_back(r * std::cos(t), r * std::sin(t), h * static_cast<double>(j) / static_cast<double>(nv - 1));
  }
  const BSplineSheet s(nu, nv, std::move(pts));
  EXPECT_NEAR(s.area(), 0.5 * std::numbers::pi * r * h, 1e-4);
  const SheetFrame f = s.frame(0.5, 0.5);
  const Vec3 p = s.point(0.5, 0.5);
  EXPECT_GT(std::abs(f.normal.dot(Vec3(p.x(), p.y(), 0).normalized())), 0.999);
}

TEST(BSplineSheet, ClosestParameterProjectsOntoThePlane) {
  const BSplineSheet s = flat_sheet({0, 0, 0}, {2, 0, 0}, {0, 1, 0}, 4);
  const Vec2 uv = s.closest_parameter({0.5, 0.25, 0.7});
  EXPECT_NEAR(uv.x(), 0.25, 1e-9);
  EXPECT_NEAR(uv.y(), 0.25, 1e-9);
  const Vec2 outside = s.closest_parameter({-3, 5, 1});
  EXPECT_NEAR(outside.x(), 0.0, 1e-12);
  EXPECT_NEAR(outside.y(), 1.0, 1e-12);
}

TEST(BSplineSheet, DegenerateSheetHasFiniteNormals) {
  // Every control point on one line: zero area, but frames stay unit and finite.
  std::vector<Vec3> pts;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) pts.emplace_back(i * 0.1, 0, 0);
  const BSplineSheet s(4, 4, std::move(pts));
  EXPECT_NEAR(s.area(), 0.0, 1e-12);
  const SheetFrame f = s.frame(0.4, 0.6);
  EXPECT_TRUE(f.normal.allFinite());
  EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
  EXPECT_TRUE(s.closest_parameter({0.1, 1, 1}).allFinite());
}

TEST(BSplineSheet, RejectsMismatchedGrid) {
  EXPECT_THROW(BSplineSheet(3, 3, std::vector<Vec3>(8, Vec3::Zero())), InvalidInput);
  EXPECT_THROW(BSplineSheet(0, 3, {}), InvalidInput);
}

}  // namespace
}  // namespace topomorph
