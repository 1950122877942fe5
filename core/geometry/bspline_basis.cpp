// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: clamped uniform B-spline bases.
#include "core/geometry/bspline_basis.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace topomorph {
namespace {

// Knot t_i of the clamped uniform vector (i in 0..n+p).
double knot(std::size_t i, std::size_t n, int p) {
  const auto pp = static_cast<std::size_t>(p);
  if (i <= pp) return 0.0;
  if (i >= n) return 1.0;
  return static_cast<double>(i - pp) / static_cast<double>(n - pp);
}

// The knot span of u and the Cox-de Boor triangle there (The NURBS Book, A2.3): ndu[r][p] are the
// weights, the column p-1 with the knot differences below the diagonal gives the derivatives.
struct CoxDeBoorTriangle {
  int p = 0;
  std::size_t first = 0;
  double ndu[4][4] = {};
};

CoxDeBoorTriangle cox_de_boor(std::size_t n, double u) {
  assert(n >= 1 && "a spline needs a control point");
  CoxDeBoorTriangle t;
  const int p = spline_degree(n);
  t.p = p;
  t.ndu[0][0] = 1.0;
  if (p == 0) return t;
  if (!(u >= 0.0)) u = 0.0;  // also maps NaN to 0
  u = std::min(u, 1.0);
  const auto pp = static_cast<std::size_t>(p);
  // Knot span: the largest s in [p, n-1] with t_s <= u (the last span is closed at u = 1).
  const std::size_t interior = n - pp;
  const std::size_t s = pp + std::min(static_cast<std::size_t>(u * static_cast<double>(interior)), interior - 1);
  t.first = s - pp;
  double left[4], right[4];
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knot(s + 1 - static_cast<std::size_t>(j), n, p);
    right[j] = knot(s + static_cast<std::size_t>(j), n, p) - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      t.ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = t.ndu[r][j - 1] / t.ndu[j][r];
      t.ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    t.ndu[j][j] = saved;
  }
  return t;
}

}  // namespace

BasisAtParameter clamped_basis(std::size_t n, double u) {
  const CoxDeBoorTriangle t = cox_de_boor(n, u);
  const int p = t.p;
  BasisAtParameter out;
  out.first = t.first;
  out.count = static_cast<std::size_t>(p) + 1;
  for (int r = 0; r <= p; ++r) out.weight[static_cast<std::size_t>(r)] = t.ndu[r][p];
  if (p == 0) return out;
  // First derivative: p * (N_{r,p-1}/(t_{r+p}-t_r) - N_{r+1,p-1}/(t_{r+p+1}-t_{r+1})).
  for (int r = 0; r <= p; ++r) {
    double d = 0.0;
    if (r >= 1) d += t.ndu[r - 1][p - 1] / t.ndu[p][r - 1];
    if (r <= p - 1) d -= t.ndu[r][p - 1] / t.ndu[p][r];
    out.derivative[static_cast<std::size_t>(r)] = p * d;
  }
  return out;
}

BasisValues clamped_basis_values(std::size_t n, double u) {
  const CoxDeBoorTriangle t = cox_de_boor(n, u);
  BasisValues out;
  out.first = t.first;
  out.count = static_cast<std::size_t>(t.p) + 1;
  for (int r = 0; r <= t.p; ++r) out.weight[static_cast<std::size_t>(r)] = t.ndu[r][t.p];
  return out;
}

}  // namespace topomorph
