// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: least-squares curve fitting.
#include "core/ingest/fit_curve.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>

#include "core/common/errors.h"
#include "core/geometry/bspline_basis.h"

namespace topomorph {

BSplineCurve fit_curve(const CurvePath& path, const FitCurveOptions& options) {
  TOPOMORPH_CHECK(options.controls >= 4, "fit_curve: a cubic curve needs at least 4 controls");
  TOPOMORPH_CHECK(path.points.size() >= 2 && path_length(path) > 0.0, "fit_curve: the path has no length");
  const std::size_t n = options.controls;
  const std::size_t s = options.samples > 0 ? options.samples : std::max<std::size_t>(200, 8 * n);
  const std::vector<Vec3> points = resample_path(path, s);

  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < s; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(s - 1);
    const BasisAtParameter b = clamped_basis(n, u);
    for (std::size_t r = 0; r < b.count; ++r) {
      const auto row = static_cast<Eigen::Index>(b.first + r);
      for (std::size_t c = 0; c < b.count; ++c) normal(row, static_cast<Eigen::Index>(b.first + c)) += b.weight[r] * b.weight[c];
      rhs.row(row) += b.weight[r] * points[i].transpose();
    }
  }
  // Second differences, scaled so the penalty weighs the same whatever the sample count.
  const double lambda = options.smoothing * static_cast<double>(s) / static_cast<double>(n);
  for (std::size_t j = 1; j + 1 < n; ++j) {
    const Eigen::Index idx[3] = {static_cast<Eigen::Index>(j - 1), static_cast<Eigen::Index>(j),
                                 static_cast<Eigen::Index>(j + 1)};
    const double w[3] = {1.0, -2.0, 1.0};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) normal(idx[a], idx[b]) += lambda * w[a] * w[b];
  }
  const Eigen::MatrixXd solution = normal.ldlt().solve(rhs);
  std::vector<Vec3> controls(n);
  for (std::size_t j = 0; j < n; ++j) controls[j] = solution.row(static_cast<Eigen::Index>(j)).transpose();
  if (path.closed) {
    // The fit leaves the two ends within round-off of each other; make the loop exactly closed.
    const Vec3 joint = 0.5 * (controls.front() + controls.back());
    controls.front() = controls.back() = joint;
  }
  return BSplineCurve(std::move(controls));
}

}  // namespace topomorph
