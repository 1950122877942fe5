// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: least-squares refits of clamped uniform B-splines.
#include "core/blend/spline_fit.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "core/geometry/bspline_basis.h"

namespace topomorph::detail {
namespace {

// Samples per control used by the refits: dense enough that the fit is determined (M >> count).
constexpr std::size_t kSamplesPerControl = 6;

double parameter(std::size_t j, std::size_t m) { return m > 1 ? static_cast<double>(j) / static_cast<double>(m - 1) : 0.5; }

}  // namespace

std::vector<Vec3> fit_curve_samples(std::span<const Vec3> samples, std::size_t count) {
  const std::size_t m = samples.size();
  std::vector<Vec3> out(count, samples.front());
  if (count == 1) {
    Vec3 mean = Vec3::Zero();
    for (const Vec3& s : samples) mean += s;
    out[0] = mean / static_cast<double>(m);
    return out;
  }
  out.front() = samples.front();
  out.back() = samples.back();
  if (count == 2) return out;
  // Interior controls c_1..c_{n-2} minimise Σ_j |Σ_i N_i(u_j) c_i − s_j|² with the ends fixed
  // (normal equations; the basis matrix is banded and small, so a dense LDLT is cheapest).
  const std::size_t interior = count - 2;
  Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(interior), static_cast<Eigen::Index>(interior));
  Eigen::MatrixXd atb = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(interior), 3);
  for (std::size_t j = 0; j < m; ++j) {
    const BasisAtParameter b = clamped_basis(count, parameter(j, m));
    Vec3 rhs = samples[j];
    for (std::size_t k = 0; k < b.count; ++k) {
      const std::size_t i = b.first + k;
      if (i == 0) rhs -= b.weight[k] * out.front();
      if (i == count - 1) rhs -= b.weight[k] * out.back();
    }
    for (std::size_t k = 0; k < b.count; ++k) {
      const std::size_t i = b.first + k;
      if (i == 0 || i == count - 1) continue;
      const auto r = static_cast<Eigen::Index>(i - 1);
      atb.row(r) += b.weight[k] * rhs.transpose();
      for (std::size_t l = 0; l < b.count; ++l) {
        const std::size_t i2 = b.first + l;
        if (i2 == 0 || i2 == count - 1) continue;
        ata(r, static_cast<Eigen::Index>(i2 - 1)) += b.weight[k] * b.weight[l];
      }
    }
  }
  // A tiny ridge keeps the system definite when samples are fewer than controls in some span.
  ata.diagonal().array() += 1e-12 * std::max(1.0, ata.diagonal().maxCoeff());
  const Eigen::MatrixXd x = ata.ldlt().solve(atb);
  for (std::size_t i = 0; i < interior; ++i) out[i + 1] = x.row(static_cast<Eigen::Index>(i)).transpose();
  return out;
}

std::vector<Vec3> refit_curve(const BSplineCurve& curve, std::size_t count, double u0, double u1) {
  if (count == curve.control_count() && u0 == 0.0 && u1 == 1.0) return curve.controls();
  const std::size_t m = std::max<std::size_t>(32, kSamplesPerControl * std::max(count, curve.control_count()));
  std::vector<Vec3> samples(m);
  for (std::size_t j = 0; j < m; ++j) samples[j] = curve.point(u0 + (u1 - u0) * parameter(j, m));
  return fit_curve_samples(samples, count);
}

std::vector<Vec3> refit_iso_line(const BSplineSheet& sheet, bool along_u, double across, std::size_t count) {
  const std::size_t along = along_u ? sheet.count_u() : sheet.count_v();
  const std::size_t m = std::max<std::size_t>(32, kSamplesPerControl * std::max(count, along));
  std::vector<Vec3> samples(m);
  for (std::size_t j = 0; j < m; ++j) {
    const double t = parameter(j, m);
    samples[j] = along_u ? sheet.point(t, across) : sheet.point(across, t);
  }
  return fit_curve_samples(samples, count);
}

std::vector<Vec3> refit_sheet(const BSplineSheet& sheet, std::size_t count_u, std::size_t count_v) {
  if (count_u == sheet.count_u() && count_v == sheet.count_v()) return sheet.controls();
  // Separable least squares: fit every sampled column along u, then every row of those along v.
  const std::size_t mu = std::max<std::size_t>(24, kSamplesPerControl * std::max(count_u, sheet.count_u()));
  const std::size_t mv = std::max<std::size_t>(24, kSamplesPerControl * std::max(count_v, sheet.count_v()));
  std::vector<std::vector<Vec3>> along_u(mv);  // along_u[k] = count_u controls of the column v_k
  std::vector<Vec3> line(mu);
  for (std::size_t k = 0; k < mv; ++k) {
    const double v = parameter(k, mv);
    for (std::size_t j = 0; j < mu; ++j) line[j] = sheet.point(parameter(j, mu), v);
    along_u[k] = fit_curve_samples(line, count_u);
  }
  std::vector<Vec3> out(count_u * count_v);
  std::vector<Vec3> column(mv);
  for (std::size_t i = 0; i < count_u; ++i) {
    for (std::size_t k = 0; k < mv; ++k) column[k] = along_u[k][i];
    const std::vector<Vec3> row = fit_curve_samples(column, count_v);
    for (std::size_t l = 0; l < count_v; ++l) out[i * count_v + l] = row[l];
  }
  return out;
}

}  // namespace topomorph::detail
