// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/blend/skeleton_frames.h: frames, encoding and twist alignment.
#include <gtest/gtest.h>

#include <cmath>

#include "core/blend/skeleton_frames.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::flat_sheet;
using testing::line_curve;

BSplineCurve arc(double radius, std::size_t controls) {
  std::vector<Vec3> c;
  for (std::size_t i = 0; i < controls; ++i) {
    const double a = 1.5 * static_cast<double>(i) / static_cast<double>(controls - 1);
    c.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.3 * a);
  }
  return BSplineCurve(c);
}

void expect_orthonormal(const Mat3& m) {
  EXPECT_NEAR((m.transpose() * m - Mat3::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
}

TEST(SkeletonFrames, CurveFramesAreOrthonormalAndFollowTheTangent) {
  const BSplineCurve c = arc(0.5, 12);
  const SkeletonFrames f(c);
  for (double u : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    const SkeletonFrame fr = f.at(u, 0.0);
    expect_orthonormal(fr.axes);
    EXPECT_GT(fr.axes.col(0).dot(c.derivative(u).normalized()), 0.999);
    EXPECT_LT((fr.origin - c.point(u)).norm(), 2e-3);  // the 101-sample polyline
  }
}

TEST(SkeletonFrames, CurveFramesDoNotTwistAlongAStraightLine) {
  const SkeletonFrames f(line_curve({0, 0, 0}, {0.3, 0.2, 1.0}, 9));
  const Vec3 n0 = f.at(0.0, 0.0).axes.col(1);
  for (double u : {0.25, 0.5, 1.0}) EXPECT_NEAR(f.at(u, 0.0).axes.col(1).dot(n0), 1.0, 1e-12);
}

TEST(SkeletonFrames, EncodeThenDecodeReturnsThePoint) {
  const SkeletonFrames curve(arc(0.5, 12));
  const SkeletonFrames sheet(flat_sheet({0, 0, 0}, {0.8, 0.1, 0}, {0, 0.6, 0.2}, 5));
  for (const SkeletonFrames* f : {&curve, &sheet})
    for (const Vec3& p : {Vec3(0.1, 0.2, 0.3), Vec3(-0.4, 0.9, 0.0), Vec3(0.45, 0.05, 0.02), Vec3(2, 2, 2)}) {
      const SkeletonCoord c = f->encode(p);
      EXPECT_GE(c.u, 0.0);
      EXPECT_LE(c.u, 1.0);
      EXPECT_LT((f->decode(c) - p).norm(), 1e-12);
    }
}

TEST(SkeletonFrames, SheetPointsProjectOntoTheirSheetPoint) {
  const BSplineSheet s = flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 0.5, 0}, 4);
  const SkeletonFrames f(s);
  const SkeletonCoord c = f.encode(Vec3(0.3, 0.2, 0.05));
  EXPECT_NEAR(c.u, 0.3, 1e-9);
  EXPECT_NEAR(c.v, 0.4, 1e-9);
  EXPECT_NEAR(c.local.z(), 0.05, 1e-12);  // along the normal
  EXPECT_NEAR(c.local.head<2>().norm(), 0.0, 1e-12);
  // Beyond the rim: clamped to the border, the rest in the frame.
  const SkeletonCoord out = f.encode(Vec3(1.2, 0.25, 0.0));
  EXPECT_NEAR(out.u, 1.0, 1e-12);
  EXPECT_NEAR(out.local.x(), 0.2, 1e-9);
}

TEST(SkeletonFrames, TwistAlignmentCarriesNormalsOntoTheReference) {
  const BSplineCurve a = line_curve({0, 0, 0}, {0, 0, 1}, 6);
  const BSplineCurve b = line_curve({0.1, 0, 0}, {0.2, 0, 1.1}, 6);
  const SkeletonFrames ref(a);
  SkeletonFrames f(b);
  f.align_twist({{&ref, 1.0}});
  for (double u : {0.0, 0.5, 1.0}) EXPECT_GT(f.at(u, 0).axes.col(1).dot(ref.at(u, 0).axes.col(1)), 0.99);
  // Aligning to itself changes nothing.
  SkeletonFrames g(a);
  g.align_twist({{&ref, 1.0}});
  EXPECT_LT((g.at(0.3, 0).axes - ref.at(0.3, 0).axes).norm(), 1e-12);
}

}  // namespace
}  // namespace topomorph
