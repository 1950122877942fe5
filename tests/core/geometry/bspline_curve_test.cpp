// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/geometry/bspline_curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/common/errors.h"
#include "core/geometry/bspline_basis.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::line_curve;

TEST(BSplineBasis, PartitionOfUnityAndDerivativesSumToZero) {
  for (std::size_t n : {1u, 2u, 3u, 4u, 5u, 9u, 37u}) {
    for (int k = 0; k <= 100; ++k) {
      const double u = k / 100.0;
      const BasisAtParameter b = clamped_basis(n, u);
      double sum = 0.0, dsum = 0.0;
      for (std::size_t i = 0; i < b.count; ++i) {
        EXPECT_GE(b.weight[i], -1e-15);
        sum += b.weight[i];
        dsum += b.derivative[i];
      }
      EXPECT_NEAR(sum, 1.0, 1e-12) << "n=" << n << " u=" << u;
      EXPECT_NEAR(dsum, 0.0, 1e-9) << "n=" << n << " u=" << u;
      EXPECT_LE(b.first + b.count, n);
    }
  }
}

TEST(BSplineBasis, DerivativeMatchesFiniteDifference) {
  const std::size_t n = 7;
  for (double u : {0.05, 0.3, 0.51, 0.77, 0.95}) {
    const auto b = clamped_basis(n, u);
    const auto bp = clamped_basis(n, u + 1e-6), bm = clamped_basis(n, u - 1e-6);
    std::vector<double> wp(n, 0.0), wm(n, 0.0);
    for (std::size_t i = 0; i < bp.count; ++i) wp[bp.first + i] = bp.weight[i];
    for (std::size_t i = 0; i < bm.count; ++i) wm[bm.first + i] = bm.weight[i];
    for (std::size_t i = 0; i < b.count; ++i)
      EXPECT_NEAR(b.derivative[i], (wp[b.first + i] - wm[b.first + i]) / 2e-6, 1e-5) << "u=" << u;
  }
}

TEST(BSplineBasis, ValuesAloneAreTheSameDoublesAsWithDerivatives) {
  for (std::size_t n : {1u, 2u, 3u, 4u, 5u, 9u, 37u}) {
    for (double u : {-0.5, 0.0, 1e-9, 0.125, 0.3, 0.5, 0.77, 1.0 - 1e-12, 1.0, 2.0, std::nan("")}) {
      const BasisAtParameter full = clamped_basis(n, u);
      const BasisValues values = clamped_basis_values(n, u);
      ASSERT_EQ(values.first, full.first) << "n=" << n << " u=" << u;
      ASSERT_EQ(values.count, full.count) << "n=" << n << " u=" << u;
      for (std::size_t i = 0; i < full.count; ++i) EXPECT_EQ(values.weight[i], full.weight[i]) << "n=" << n << " u=" << u;
    }
  }
}

TEST(BSplineCurve, InterpolatesEndPointsAndReproducesLines) {
  const Vec3 a{0.1, -0.2, 0.3}, b{1.1, 0.8, -0.7};
  for (std::size_t n : {2u, 3u, 4u, 10u, 36u}) {
    const BSplineCurve c = line_curve(a, b, n);
    EXPECT_LT((c.point(0.0) - a).norm(), 1e-12);
    EXPECT_LT((c.point(1.0) - b).norm(), 1e-12);
    // Evenly spaced controls on a line: the clamped spline stays on the line.
    for (int k = 0; k <= 20; ++k) {
      const Vec3 p = c.point(k / 20.0);
      const Vec3 d = (b - a).normalized();
      EXPECT_LT(((p - a) - (p - a).dot(d) * d).norm(), 1e-12);
    }
    EXPECT_NEAR(c.length(), (b - a).norm(), 1e-9);
    EXPECT_EQ(c.degree(), n >= 4 ? 3 : static_cast<int>(n) - 1);
  }
}

TEST(BSplineCurve, SingleControlPointIsAPoint) {
  const BSplineCurve c({Vec3(1, 2, 3)});
  EXPECT_EQ(c.degree(), 0);
  EXPECT_EQ(c.point(0.7), Vec3(1, 2, 3));
  EXPECT_EQ(c.length(), 0.0);
  EXPECT_TRUE(c.frame(0.5).tangent.allFinite());
}

TEST(BSplineCurve, RejectsEmptyControls) { EXPECT_THROW(BSplineCurve(std::vector<Vec3>{}), InvalidInput); }

// A circle fitted by many control points: the spline stays within the control polygon's sagitta.
BSplineCurve circle(double radius, std::size_t n) {
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n - 1);
    pts.emplace_back(radius * std::cos(t), radius * std::sin(t), 0.0);
  }
  return BSplineCurve(std::move(pts));
}

TEST(BSplineCurve, CircleLengthAndFrames) {
  const double r = 0.5;
  const BSplineCurve c = circle(r, 400);
  EXPECT_NEAR(c.length(), 2.0 * std::numbers::pi * r, 2e-4);
  for (double u : {0.1, 0.25, 0.5, 0.8}) {
    const Vec3 p = c.point(u);
    EXPECT_NEAR(p.norm(), r, 1e-4);
    const CurveFrame f = c.frame(u);
    EXPECT_NEAR(f.tangent.norm(), 1.0, 1e-12);
    EXPECT_NEAR(f.tangent.dot(f.normal), 0.0, 1e-9);
    EXPECT_NEAR(f.binormal.norm(), 1.0, 1e-9);
    // On a circle the normal points to the centre and the binormal along ±z.
    EXPECT_GT(f.normal.dot(-p.normalized()), 0.99);
    EXPECT_GT(std::abs(f.binormal.z()), 0.99);
  }
}

TEST(BSplineCurve, ClosestParameterRecoversSamples) {
  const BSplineCurve c = circle(1.0, 64);
  for (double u : {0.0, 0.13, 0.5, 0.71, 1.0}) {
    const Vec3 p = c.point(u);
    const Vec3 off = p + 0.05 * c.frame(u).binormal;  // lift off the curve's plane
    EXPECT_LT((c.point(c.closest_parameter(off)) - p).norm(), 1e-6) << "u=" << u;
  }
  const BSplineCurve line = line_curve({0, 0, 0}, {2, 0, 0}, 4);
  EXPECT_NEAR(line.closest_parameter({-5, 1, 0}), 0.0, 1e-12);
  EXPECT_NEAR(line.closest_parameter({0.5, 3, 0}), 0.25, 1e-9);
}

TEST(BSplineCurve, SamplingAndBoundingBoxAndTransform) {
  BSplineCurve c = line_curve({0, 0, 0}, {0, 0, 1}, 4);  // Bezier: parameter = arc fraction
  const auto s = c.sample(6);
  ASSERT_EQ(s.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(s[i].z(), i / 5.0, 1e-12);
  EXPECT_EQ(c.sample(1).size(), 1u);
  Affine3 m = Affine3::Identity();
  m.translate(Vec3(1, 2, 3));
  m.scale(2.0);
  c.transform(m);
  EXPECT_LT((c.point(1.0) - Vec3(1, 2, 5)).norm(), 1e-12);
  const Box3 box = c.bounding_box();
  EXPECT_NEAR(box.sizes().z(), 2.0, 1e-12);
}

}  // namespace
}  // namespace topomorph
