// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: least-squares refits of clamped uniform B-splines to another control count, sub-range or
// iso-line (the code's equalizeSuperNodeResolutions, done by fitting instead of polygon resampling).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/common/math.h"
#include "core/geometry/bspline_curve.h"
#include "core/geometry/bspline_sheet.h"

namespace topomorph::detail {

/// Controls of the clamped uniform spline with `count` controls that best fits (least squares, end
/// points interpolated) the polyline `samples`, taken at parameters j/(M−1), j < M.
/// samples: M × 3, M >= 2; count >= 1. Returns count × 3, same units as the samples.
[[nodiscard]] std::vector<Vec3> fit_curve_samples(std::span<const Vec3> samples, std::size_t count);

/// The curve's parameter range [u0, u1] refitted to `count` controls (an exact copy when the range is
/// [0, 1] and the count is unchanged). \pre 0 <= u0 < u1 <= 1, count >= 1.
[[nodiscard]] std::vector<Vec3> refit_curve(const BSplineCurve& curve, std::size_t count, double u0 = 0.0, double u1 = 1.0);

/// The iso-line of a sheet (along u at v = across when along_u, else along v at u = across), fitted
/// with `count` controls.
[[nodiscard]] std::vector<Vec3> refit_iso_line(const BSplineSheet& sheet, bool along_u, double across, std::size_t count);

/// The sheet refitted to count_u × count_v controls, u-major (an exact copy when the grid is unchanged).
[[nodiscard]] std::vector<Vec3> refit_sheet(const BSplineSheet& sheet, std::size_t count_u, std::size_t count_v);

}  // namespace topomorph::detail
