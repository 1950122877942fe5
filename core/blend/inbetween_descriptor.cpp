// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a shape descriptor of in-betweens.
#include "core/blend/inbetween_descriptor.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <tuple>
#include <vector>

#include "core/geometry/bspline_basis.h"

namespace topomorph {

namespace {

void describe_geometry(const StructureGraph& graph, InBetweenDescriptor& out) {
  // Extents from the control polygons (upper bounds of the true lengths, enough to spread samples):
  // a curve's polygon length, a sheet's corner-parallelogram side; about kBudget samples in all.
  constexpr double kBudget = 96.0;
  std::vector<double> extent;
  double total = 0.0;
  for (const Part& p : graph.parts) {
    const std::vector<Vec3>& c = p.controls();
    double e = 0.0;
    if (p.is_curve()) {
      for (std::size_t i = 1; i < c.size(); ++i) e += (c[i] - c[i - 1]).norm();
    } else {
      const BSplineSheet& s = p.sheet();
      const Vec3 du = s.control(s.count_u() - 1, 0) - s.control(0, 0), dv = s.control(0, s.count_v() - 1) - s.control(0, 0);
      e = std::sqrt(du.cross(dv).norm());
    }
    extent.push_back(e);
    total += p.is_curve() ? e : 2.0 * e;  // a sheet of side e takes about (e/h)² ≈ 2e/h of the budget here
  }
  const double h = std::max(total / kBudget, 1e-12);
  // Samples at the parameters BSplineCurve::sample / BSplineSheet::sample use, with the basis of each
  // (control count, sample count) evaluated once per graph (parts share a few counts), stored by
  // coordinate so the pair loop below runs over flat arrays.
  struct Table {
    std::size_t controls = 0, e = 0;
    bool sheet = false;
    std::vector<BasisAtParameter> basis;
  };
  // A deque, so the reference a sheet holds to its u table survives adding its v table.
  std::deque<Table> tables;
  const auto table = [&](std::size_t controls, std::size_t e, bool sheet) -> const std::vector<BasisAtParameter>& {
    for (const Table& t : tables)
      if (t.controls == controls && t.e == e && t.sheet == sheet) return t.basis;
    Table t{controls, e, sheet, {}};
    const double step = 1.0 / static_cast<double>(e - 1);
    for (std::size_t i = 0; i < e; ++i)
      t.basis.push_back(
          clamped_basis(controls, sheet ? static_cast<double>(i) * step : static_cast<double>(i) / static_cast<double>(e - 1)));
    tables.push_back(std::move(t));
    return tables.back().basis;
  };
  std::vector<double> xs, ys, zs;
  const auto add = [&](const Vec3& p) {
    xs.push_back(p.x());
    ys.push_back(p.y());
    zs.push_back(p.z());
  };
  for (std::size_t k = 0; k < graph.part_count(); ++k) {
    const Part& p = graph.parts[PartId(k)];
    if (p.is_curve()) {
      const auto e = static_cast<std::size_t>(std::clamp(std::lround(extent[k] / h) + 1, 2L, 12L));
      const std::vector<Vec3>& c = p.curve().controls();
      for (const BasisAtParameter& b : table(c.size(), e, false)) {
        Vec3 x = Vec3::Zero();
        for (std::size_t i = 0; i < b.count; ++i) x += b.weight[i] * c[b.first + i];
        add(x);
      }
    } else {
      const auto e = static_cast<std::size_t>(std::clamp(std::lround(std::sqrt(2.0 * extent[k] / h)) + 1, 2L, 6L));
      const BSplineSheet& sheet = p.sheet();
      const std::vector<BasisAtParameter>& bu = table(sheet.count_u(), e, true);
      const std::vector<BasisAtParameter>& bv = table(sheet.count_v(), e, true);
      for (std::size_t i = 0; i < e; ++i)
        for (std::size_t j = 0; j < e; ++j) {
          Vec3 x = Vec3::Zero();
          for (std::size_t a = 0; a < bu[i].count; ++a) {
            Vec3 row = Vec3::Zero();
            for (std::size_t b = 0; b < bv[j].count; ++b)
              row += bv[j].weight[b] * sheet.control(bu[i].first + a, bv[j].first + b);
            x += bu[i].weight[a] * row;
          }
          add(x);
        }
    }
  }
  // Squared distances of all pairs into one flat array, then their bins. Each bin receives the same
  // float weight once per pair in it, so counting first and adding the weight that many times gives
  // its sum bit for bit as adding pair by pair. The loops are branch-free passes over flat arrays
  // (this file is built with -fno-math-errno, so sqrt gives the same values without an errno branch).
  const std::size_t np = xs.size();
  const std::size_t pairs = np * (np - 1) / 2;
  const auto d = std::make_unique_for_overwrite<double[]>(pairs);  // every entry written below
  for (std::size_t i = 0, k = 0; i < np; ++i) {
    const double xi = xs[i], yi = ys[i], zi = zs[i];
    const std::size_t m = np - i - 1;
    const double* xj = xs.data() + i + 1;
    const double* yj = ys.data() + i + 1;
    const double* zj = zs.data() + i + 1;
    double* row = d.get() + k;
    for (std::size_t j = 0; j < m; ++j) {
      const double dx = xi - xj[j], dy = yi - yj[j], dz = zi - zj[j];
      row[j] = dx * dx + dy * dy + dz * dz;
    }
    k += m;
  }
  double largest = 0.0;
  for (std::size_t k = 0; k < pairs; ++k) largest = std::max(largest, d[k]);
  if (pairs > 0 && largest > 0.0) {
    const double bins = static_cast<double>(out.d2.size());
    const double scale = 1.0 / std::sqrt(largest);
    const auto bin = std::make_unique_for_overwrite<std::int32_t[]>(pairs);
    for (std::size_t k = 0; k < pairs; ++k)
      bin[k] = static_cast<std::int32_t>(std::min(bins - 1.0, std::sqrt(d[k]) * scale * bins));
    std::array<std::size_t, std::tuple_size_v<decltype(out.d2)>> counts{};
    for (std::size_t k = 0; k < pairs; ++k) ++counts[static_cast<std::size_t>(bin[k])];
    const float weight = 1.0f / static_cast<float>(pairs);
    for (std::size_t b = 0; b < counts.size(); ++b)
      for (std::size_t k = 0; k < counts[b]; ++k) out.d2[b] += weight;
  }
}

void describe_contacts(const StructureGraph& graph, InBetweenDescriptor& out) {
  const auto n = static_cast<Eigen::Index>(graph.part_count());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (const Contact& c : graph.contacts) {
    if (c.a == c.b) continue;
    a(static_cast<Eigen::Index>(c.a.index()), static_cast<Eigen::Index>(c.b.index())) = 1.0;
    a(static_cast<Eigen::Index>(c.b.index()), static_cast<Eigen::Index>(c.a.index())) = 1.0;
  }
  const Eigen::VectorXd degree = a.rowwise().sum();
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (degree(i) > 0) l(i, i) = 1.0;
    for (Eigen::Index j = 0; j < n; ++j)
      if (a(i, j) > 0) l(i, j) -= 1.0 / std::sqrt(degree(i) * degree(j));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(l, Eigen::EigenvaluesOnly);
  Eigen::VectorXd lambda = eig.eigenvalues();  // ascending
  const std::size_t q = out.spectrum.size();
  for (std::size_t k = 0; k < q; ++k) {
    const double pos = n > 1 ? static_cast<double>(k) / static_cast<double>(q - 1) * static_cast<double>(n - 1) : 0.0;
    const auto lo = static_cast<Eigen::Index>(std::floor(pos));
    const Eigen::Index hi = std::min<Eigen::Index>(lo + 1, n - 1);
    const double w = pos - static_cast<double>(lo);
    out.spectrum[k] = static_cast<float>(std::clamp((1.0 - w) * lambda(lo) + w * lambda(hi), 0.0, 2.0));
  }
}

// The contact graph as the spectrum reads it: unordered pairs of distinct parts, sorted, unique.
void contact_pairs(const StructureGraph& graph, std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) {
  out.clear();
  for (const Contact& c : graph.contacts) {
    if (c.a == c.b) continue;
    const auto a = static_cast<std::uint32_t>(c.a.index()), b = static_cast<std::uint32_t>(c.b.index());
    out.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace

InBetweenDescriptor describe_shape(const StructureGraph& graph) {
  InBetweenDescriptor out;
  describe_geometry(graph, out);
  describe_contacts(graph, out);
  return out;
}

InBetweenDescriptor describe_shape(const StructureGraph& graph, DescriptorCache& cache) {
  InBetweenDescriptor out;
  describe_geometry(graph, out);
  contact_pairs(graph, cache.scratch_);
  if (cache.valid_ && cache.parts_ == graph.part_count() && cache.scratch_ == cache.pairs_) {
    out.spectrum = cache.spectrum_;  // the same adjacency: the same Laplacian, the same eigenvalues
    return out;
  }
  describe_contacts(graph, out);
  cache.valid_ = true;
  cache.parts_ = graph.part_count();
  std::swap(cache.pairs_, cache.scratch_);
  cache.spectrum_ = out.spectrum;
  return out;
}

double descriptor_distance(const InBetweenDescriptor& a, const InBetweenDescriptor& b, const DescriptorOptions& options) {
  double geometry = 0.0, spectral = 0.0;
  for (std::size_t i = 0; i < a.d2.size(); ++i) geometry += std::abs(static_cast<double>(a.d2[i]) - b.d2[i]);
  for (std::size_t i = 0; i < a.spectrum.size(); ++i) spectral += std::abs(static_cast<double>(a.spectrum[i]) - b.spectrum[i]);
  geometry *= 0.5;
  spectral /= 2.0 * static_cast<double>(a.spectrum.size());
  return options.geometry_weight * geometry + options.spectral_weight * spectral;
}

}  // namespace topomorph
