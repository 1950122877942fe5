// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a clamped cubic B-spline curve fitted to a part's middle path (thesis §4.4.1:
// "piecewise cubic B-spline fitting to obtain a parametric curve that best fits the sampled points").
#pragma once

#include <cstddef>

#include "core/geometry/bspline_curve.h"
#include "core/ingest/curve_path.h"

namespace topomorph {

struct FitCurveOptions {
  /// Control points; the authors' curves have 28–38 (ORIGINAL-CODE-FACTS §1.1). ≥ 4.
  std::size_t controls = 30;
  /// Weight of the second-difference penalty on the controls relative to the data term (per
  /// sample and control): keeps controls evenly spaced where the path is noisy or straight.
  double smoothing = 1e-3;
  /// Path samples fitted; 0 picks max(200, 8 · controls).
  std::size_t samples = 0;
};

/// Least-squares clamped uniform cubic B-spline through `path`, parametrised by arc length: the
/// path is resampled evenly, sample i gets u = i / (S − 1), and the controls minimise
/// Σ |C(u_i) − p_i|² + λ Σ |c_{j−1} − 2 c_j + c_{j+1}|². A closed path gives a curve that starts and
/// ends at the same point. \pre path has ≥ 2 points and positive length, options.controls ≥ 4
/// (throws InvalidInput).
[[nodiscard]] BSplineCurve fit_curve(const CurvePath& path, const FitCurveOptions& options = {});

}  // namespace topomorph
