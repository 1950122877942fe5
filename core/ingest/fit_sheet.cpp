// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: least-squares sheet fitting over a mid-surface.
#include "core/ingest/fit_sheet.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "core/common/errors.h"
#include "core/geometry/bspline_basis.h"

namespace topomorph {
namespace {

// A sign for a principal axis that does not depend on the eigen solver: its largest component > 0.
Vec3 canonical(Vec3 axis) {
  Eigen::Index k = 0;
  axis.cwiseAbs().maxCoeff(&k);
  return axis[k] < 0 ? Vec3(-axis) : axis;
}

// (u, v) with bilinear(q, u, v) = p, by Newton steps from the centre.
Vec2 invert_bilinear(const Vec2 q[4], const Vec2& p) {
  Vec2 uv(0.5, 0.5);
  for (int it = 0; it < 12; ++it) {
    const double u = uv.x(), v = uv.y();
    const Vec2 f = (1 - u) * (1 - v) * q[0] + u * (1 - v) * q[1] + u * v * q[2] + (1 - u) * v * q[3] - p;
    const Vec2 du = (1 - v) * (q[1] - q[0]) + v * (q[2] - q[3]);
    const Vec2 dv = (1 - u) * (q[3] - q[0]) + u * (q[2] - q[1]);
    const double det = du.x() * dv.y() - du.y() * dv.x();
    if (!(std::abs(det) > 1e-300)) break;
    const Vec2 step((f.x() * dv.y() - f.y() * dv.x()) / det, (du.x() * f.y() - du.y() * f.x()) / det);
    uv -= step;
    if (step.norm() < 1e-12) break;
  }
  return uv;
}

std::size_t count_for(double length, const FitSheetOptions& o) {
  if (!(o.control_spacing > 0.0)) return o.min_controls;
  const auto n = static_cast<std::size_t>(std::lround(length / o.control_spacing));
  return std::clamp(n, o.min_controls, o.max_controls);
}

}  // namespace

BSplineSheet fit_sheet(const std::vector<Vec3>& samples, const FitSheetOptions& options) {
  TOPOMORPH_CHECK(options.min_controls >= 4 && options.max_controls >= options.min_controls,
                  "fit_sheet: control counts must satisfy 4 <= min <= max");
  TOPOMORPH_CHECK(samples.size() >= 4, "fit_sheet: needs at least 4 samples");
  for (const Vec3& p : samples) TOPOMORPH_CHECK(p.allFinite(), "fit_sheet: a sample is not finite");
  const Vec3 c = std::accumulate(samples.begin(), samples.end(), Vec3(Vec3::Zero())) / static_cast<double>(samples.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : samples) cov += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
  Vec3 e1 = canonical(pca.eigenvectors().col(2)), e2 = canonical(pca.eigenvectors().col(1));
  if (options.frame_box_slack > 0.0) {
    const Vec3 normal = e1.cross(e2);
    std::vector<Vec2> plane(samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) plane[k] = Vec2((samples[k] - c).dot(e1), (samples[k] - c).dot(e2));
    const auto box_area = [&](double angle) {
      const Vec2 a(std::cos(angle), std::sin(angle)), b(-a.y(), a.x());
      double lo_a = std::numeric_limits<double>::infinity(), hi_a = -lo_a, lo_b = lo_a, hi_b = -lo_a;
      for (const Vec2& f : plane) {
        lo_a = std::min(lo_a, f.dot(a));
        hi_a = std::max(hi_a, f.dot(a));
        lo_b = std::min(lo_b, f.dot(b));
        hi_b = std::max(hi_b, f.dot(b));
      }
      return std::pair{(hi_a - lo_a) * (hi_b - lo_b), hi_a - lo_a >= hi_b - lo_b};
    };
    constexpr int kSteps = 180;  // 0.5° over a quarter turn
    double best_angle = 0.0, best = box_area(0.0).first;
    for (int k = 1; k < kSteps; ++k) {
      const double angle = 0.5 * std::numbers::pi * k / kSteps;
      if (const double area = box_area(angle).first; area < best) {
        best = area;
        best_angle = angle;
      }
    }
    if (box_area(0.0).first > options.frame_box_slack * best) {
      const Vec3 a = std::cos(best_angle) * e1 + std::sin(best_angle) * e2;
      const Vec3 b = normal.cross(a);
      const bool a_longer = box_area(best_angle).second;
      e1 = canonical(a_longer ? a : b);
      e2 = canonical(a_longer ? b : a);
    }
  }

  if (options.frame == FitSheetOptions::Frame::Upright) {
    const Vec3 normal = e1.cross(e2);
    const bool swap = std::abs(normal.z()) < options.upright_normal_z ? std::abs(e1.z()) > std::abs(e2.z())
                                                                      : std::abs(e2.x()) > std::abs(e1.x());
    if (swap) std::swap(e1, e2);
  }

  if (options.outward_from) {
    const Vec3 offset = c - *options.outward_from;
    const Vec3 horizontal(offset.x(), offset.y(), 0.0);
    constexpr double kSteepest = 0.7071067811865476;  // |z| of an axis 45° from horizontal
    for (Vec3* e : {&e1, &e2})
      if (std::abs(e->z()) < kSteepest && std::abs(horizontal.dot(*e)) > options.outward_min && horizontal.dot(*e) < 0.0)
        *e = -*e;
  }

  std::vector<Vec2> flat(samples.size());
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    flat[k] = Vec2((samples[k] - c).dot(e1), (samples[k] - c).dot(e2));
    lo = lo.cwiseMin(flat[k]);
    hi = hi.cwiseMax(flat[k]);
  }
  const Vec2 range = hi - lo;
  TOPOMORPH_CHECK(range.x() > 0.0 && range.y() > 0.0, "fit_sheet: the samples do not span a plane");

  // Outline quad: extremes along the diagonals of the outline's box, in box-normalised coordinates
  // so a long, narrow plate finds its corners as well as a square one.
  const Vec2 diagonals[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};  // corners (0,0) (1,0) (1,1) (0,1)
  Vec2 quad[4];
  for (int q = 0; q < 4; ++q) {
    double best = -std::numeric_limits<double>::infinity();
    for (const Vec2& f : flat) {
      const Vec2 unit = (f - lo).cwiseQuotient(range);
      const double score = unit.dot(diagonals[q]);
      if (score > best) {
        best = score;
        quad[q] = f;
      }
    }
  }

  const std::size_t nu = count_for(range.x(), options), nv = count_for(range.y(), options);
  const auto unknowns = static_cast<Eigen::Index>(nu * nv);
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(unknowns, unknowns);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, 3);
  std::size_t used = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    Vec2 uv = invert_bilinear(quad, flat[k]);
    if (!uv.allFinite() || uv.minCoeff() < -0.3 || uv.maxCoeff() > 1.3) continue;
    uv = uv.cwiseMax(0.0).cwiseMin(1.0);
    const BasisAtParameter bu = clamped_basis(nu, uv.x()), bv = clamped_basis(nv, uv.y());
    Eigen::Index index[16];
    double weight[16];
    std::size_t m = 0;
    for (std::size_t i = 0; i < bu.count; ++i)
      for (std::size_t j = 0; j < bv.count; ++j) {
        index[m] = static_cast<Eigen::Index>((bu.first + i) * nv + bv.first + j);
        weight[m++] = bu.weight[i] * bv.weight[j];
      }
    for (std::size_t a = 0; a < m; ++a) {
      for (std::size_t b = 0; b < m; ++b) normal(index[a], index[b]) += weight[a] * weight[b];
      rhs.row(index[a]) += weight[a] * samples[k].transpose();
    }
    ++used;
  }
  TOPOMORPH_CHECK(used >= 4, "fit_sheet: too few samples fall inside the fitted outline");
  const double lambda = options.smoothing * static_cast<double>(used) / static_cast<double>(nu * nv);
  auto penalise = [&](Eigen::Index a, Eigen::Index b, Eigen::Index d) {
    const Eigen::Index idx[3] = {a, b, d};
    const double w[3] = {1.0, -2.0, 1.0};
    for (int x = 0; x < 3; ++x)
      for (int y = 0; y < 3; ++y) normal(idx[x], idx[y]) += lambda * w[x] * w[y];
  };
  for (std::size_t i = 0; i < nu; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      const auto at = [nv](std::size_t a, std::size_t b) { return static_cast<Eigen::Index>(a * nv + b); };
      if (i >= 1 && i + 1 < nu) penalise(at(i - 1, j), at(i, j), at(i + 1, j));
      if (j >= 1 && j + 1 < nv) penalise(at(i, j - 1), at(i, j), at(i, j + 1));
    }
  const Eigen::MatrixXd solution = normal.ldlt().solve(rhs);
  std::vector<Vec3> controls(nu * nv);
  for (std::size_t k = 0; k < controls.size(); ++k) controls[k] = solution.row(static_cast<Eigen::Index>(k)).transpose();
  for (const Vec3& p : controls) TOPOMORPH_CHECK(p.allFinite(), "fit_sheet: the fit is singular (samples too sparse)");
  return BSplineSheet(nu, nv, std::move(controls));
}

}  // namespace topomorph
