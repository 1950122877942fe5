// SPDX-License-Identifier: GPL-3.0-or-later
// Point correspondence inside matched parts (thesis §4.4.2).
#include "core/blend/part_alignment.h"

#include <gtest/gtest.h>

#include "core/blend/spline_fit.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::flat_sheet;
using testing::line_curve;

Part curve_part(BSplineCurve c) {
  return Part{.name = "c", .geometry = std::move(c), .mesh_path = {}, .mesh = {}, .surface_samples = {}};
}
Part sheet_part(BSplineSheet s) {
  return Part{.name = "s", .geometry = std::move(s), .mesh_path = {}, .mesh = {}, .surface_samples = {}};
}

TEST(PartAlignment, ReversesATargetCurveWhoseEndsPairCrosswise) {
  const Part s = curve_part(line_curve({0, 0, 0}, {1, 0, 0}, 6));
  const Part t = curve_part(line_curve({1.2, 0.3, 0}, {0.1, 0.3, 0}, 9));  // runs the other way
  const AlignedPartPair a = align_parts(s, t);
  EXPECT_TRUE(a.target_map.flip_u);
  EXPECT_FALSE(a.source_map.flip_u);
  const auto& sc = std::get<BSplineCurve>(a.source);
  const auto& tc = std::get<BSplineCurve>(a.target);
  EXPECT_EQ(sc.control_count(), 9u);  // max(6, 9, 4)
  EXPECT_EQ(tc.control_count(), 9u);
  EXPECT_NEAR((tc.point(0.0) - Vec3(0.1, 0.3, 0)).norm(), 0.0, 1e-9);  // its start now faces the source's start
  // Coordinates map through: the target's u = 0.25 is the common 0.75.
  EXPECT_NEAR(a.target_map.to_common({0.25, 0}, true).u, 0.75, 1e-12);
  EXPECT_NEAR(a.target_map.to_input({0.75, 0}, true).u, 0.25, 1e-12);
}

TEST(PartAlignment, RefitsKeepTheCurveShape) {
  const BSplineCurve c({{0, 0, 0}, {0.3, 0.2, 0}, {0.6, -0.1, 0.1}, {1, 0, 0.2}, {1.2, 0.3, 0.2}});
  const BSplineCurve refit(detail::refit_curve(c, 11));
  for (int k = 0; k <= 20; ++k) EXPECT_LT((refit.point(k / 20.0) - c.point(k / 20.0)).norm(), 2e-3) << k;
  EXPECT_EQ(detail::refit_curve(c, 5), c.controls());  // unchanged count: exact copy
  // A sub-range: the second half of a straight line.
  const BSplineCurve line = line_curve({0, 0, 0}, {2, 0, 0}, 7);
  const BSplineCurve half(detail::refit_curve(line, 6, 0.5, 1.0));
  EXPECT_NEAR((half.point(0.0) - Vec3(1, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((half.point(1.0) - Vec3(2, 0, 0)).norm(), 0.0, 1e-9);
}

TEST(PartAlignment, PairsSheetCornersUnderTheSquareSymmetries) {
  const Part s = sheet_part(flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 0.5, 0}, 4));
  // The same rectangle parametrised transposed and reversed: u runs along −y, v along +x.
  const Part t = sheet_part(flat_sheet({0.05, 0.5, 0}, {0, -0.5, 0}, {1, 0, 0}, 5));
  const AlignedPartPair a = align_parts(s, t);
  EXPECT_TRUE(a.target_map.swap_uv);
  const auto& ts = std::get<BSplineSheet>(a.target);
  const auto& ss = std::get<BSplineSheet>(a.source);
  EXPECT_EQ(ts.count_u(), ss.count_u());
  EXPECT_EQ(ts.count_v(), ss.count_v());
  for (double u : {0.0, 1.0})
    for (double v : {0.0, 1.0}) EXPECT_LT((ts.point(u, v) - ss.point(u, v)).norm(), 0.06) << u << v;
  // Coordinates survive the round trip.
  const PartCoord c{0.2, 0.7};
  const PartCoord back = a.target_map.to_input(a.target_map.to_common(c, false), false);
  EXPECT_NEAR(back.u, c.u, 1e-12);
  EXPECT_NEAR(back.v, c.v, 1e-12);
}

TEST(PartAlignment, ConvertsASheetToItsIsoLineNearestTheCurve) {
  // A back panel (x across, z up) and a bar near its top edge: the iso-line along x at the top.
  const Part panel = sheet_part(flat_sheet({-0.2, 0, 0.5}, {0.4, 0, 0}, {0, 0, 0.4}, 4));
  const Part bar = curve_part(line_curve({-0.2, 0, 0.88}, {0.2, 0, 0.88}));
  const AlignedPartPair a = align_parts(panel, bar);
  ASSERT_TRUE(std::holds_alternative<BSplineCurve>(a.source));
  EXPECT_TRUE(a.source_map.sheet_to_curve);
  EXPECT_TRUE(a.source_map.along_u);
  EXPECT_NEAR(a.source_map.across, 1.0, 1e-12);  // the top row (v = 1) of the {0, 1/8, …, 1} candidates
  EXPECT_LT(a.mean_distance, 0.03);
  // A contact on the panel maps to the iso-line's parameter.
  EXPECT_NEAR(a.source_map.to_common({0.3, 0.2}, false).u, 0.3, 1e-12);
  // Curve → sheet: the target sheet becomes the iso-line nearest the source curve.
  const AlignedPartPair b = align_parts(bar, panel);
  EXPECT_TRUE(b.target_map.sheet_to_curve);
  EXPECT_EQ(std::get<BSplineCurve>(b.source).control_count(), std::get<BSplineCurve>(b.target).control_count());
}

TEST(PartAlignment, CutsAPieceOfTheSourceCurve) {
  const Part s = curve_part(line_curve({0, 0, 0}, {3, 0, 0}, 10));
  const Part t = curve_part(line_curve({1, 0.1, 0}, {2, 0.1, 0}, 5));
  const AlignedPartPair a = align_parts(s, t, CurvePiece{1, 3});
  const auto& sc = std::get<BSplineCurve>(a.source);
  // Equal parameter ranges (not arc length): piece 1 of 3 runs from u = 1/3 to u = 2/3.
  EXPECT_NEAR((sc.point(0.0) - s.curve().point(1.0 / 3.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((sc.point(1.0) - s.curve().point(2.0 / 3.0)).norm(), 0.0, 1e-9);
  EXPECT_LT((sc.point(0.5) - s.curve().point(0.5)).norm(), 1e-3);
  EXPECT_NEAR(a.source_map.to_common({0.5, 0}, true).u, 0.5, 1e-12);
  EXPECT_NEAR(a.source_map.to_input({0.5, 0}, true).u, 0.5, 1e-12);
  EXPECT_NEAR(a.source_map.to_common({1.0 / 3.0, 0}, true).u, 0.0, 1e-12);
}

}  // namespace
}  // namespace topomorph
