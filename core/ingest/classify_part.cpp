// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the sheet-or-curve decision.
#include "core/ingest/classify_part.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace topomorph {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Extents of 3-D points along the principal axes of their covariance, largest first.
Vec3 principal_extents(const std::vector<Vec3>& points) {
  const Vec3 c = std::accumulate(points.begin(), points.end(), Vec3(Vec3::Zero())) / static_cast<double>(points.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : points) cov += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : points) {
    const Vec3 q = pca.eigenvectors().transpose() * (p - c);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vec3 e = hi - lo;
  return {e[2], e[1], e[0]};
}

}  // namespace

PartShapeMeasure measure_cross_sections(const std::vector<Vec3>& samples, const CurvePath& path,
                                        const ClassifyPartOptions& options) {
  PartShapeMeasure m;
  if (samples.empty()) return m;
  const double length = path.points.empty() ? 0.0 : path_length(path);
  if (!(length > 0.0)) {
    const Vec3 e = principal_extents(samples);
    m.width = e[1];
    m.thickness = e[2];
    m.aspect = e[2] > 0.0 ? e[1] / e[2] : std::numeric_limits<double>::infinity();
    return m;
  }
  const std::size_t k = std::max<std::size_t>(options.stations, 3);
  const std::vector<Vec3> station = resample_path(path, k);
  std::vector<Vec3> tangent(k);
  // Tangents over ±2 stations: a noisy path must not tilt the cutting planes.
  for (std::size_t i = 0; i < k; ++i) tangent[i] = (station[std::min(i + 2, k - 1)] - station[i < 2 ? 0 : i - 2]).normalized();
  std::vector<std::vector<Vec3>> section(k);
  for (const Vec3& s : samples) {
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < k; ++i) {
      const double d = (s - station[i]).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    section[best].push_back(s);
  }
  // The outer 15% at each end hold the caps (whose samples spread across the whole section) unless
  // the path is a loop.
  const std::size_t skip = path.closed ? 0 : static_cast<std::size_t>(std::ceil(0.15 * static_cast<double>(k)));
  std::vector<double> aspects, widths, thicknesses;
  for (std::size_t i = skip; i + skip < k; ++i) {
    if (section[i].size() < options.min_samples || !tangent[i].allFinite()) continue;
    // Project across the path, then the 2-D principal extents of the section.
    const Vec3 c =
        std::accumulate(section[i].begin(), section[i].end(), Vec3(Vec3::Zero())) / static_cast<double>(section[i].size());
    Mat3 cov = Mat3::Zero();
    const Mat3 across = Mat3::Identity() - tangent[i] * tangent[i].transpose();
    for (const Vec3& p : section[i]) {
      const Vec3 q = across * (p - c);
      cov += q * q.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
    const Vec3 major = pca.eigenvectors().col(2), minor = pca.eigenvectors().col(1);
    double lo1 = std::numeric_limits<double>::infinity(), hi1 = -lo1, lo2 = lo1, hi2 = hi1;
    for (const Vec3& p : section[i]) {
      const Vec3 q = across * (p - c);
      lo1 = std::min(lo1, q.dot(major));
      hi1 = std::max(hi1, q.dot(major));
      lo2 = std::min(lo2, q.dot(minor));
      hi2 = std::max(hi2, q.dot(minor));
    }
    const double w = hi1 - lo1, t = hi2 - lo2;
    widths.push_back(w);
    thicknesses.push_back(t);
    aspects.push_back(t > 0.0 ? w / t : std::numeric_limits<double>::infinity());
  }
  m.sections = aspects.size();
  if (aspects.empty()) {
    const Vec3 e = principal_extents(samples);
    m.width = e[1];
    m.thickness = e[2];
    m.aspect = e[2] > 0.0 ? e[1] / e[2] : std::numeric_limits<double>::infinity();
    return m;
  }
  m.aspect = median(aspects);
  m.width = median(widths);
  m.thickness = median(thicknesses);
  return m;
}

PartShapeMeasure measure_principal_extents(const std::vector<Vec3>& samples) {
  PartShapeMeasure m;
  if (samples.empty()) return m;
  const Vec3 e = principal_extents(samples);
  m.width = e[1];
  m.thickness = e[2];
  m.aspect = e[2] > 0.0 ? e[1] / e[2] : std::numeric_limits<double>::infinity();
  m.sections = 1;
  return m;
}

PartKind classify_part(const PartShapeMeasure& measure, const ClassifyPartOptions& options) {
  return measure.aspect >= options.sheet_aspect ? PartKind::Sheet : PartKind::Curve;
}

}  // namespace topomorph
