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

}  // namespace

BasisAtParameter clamped_basis(std::size_t n, double u) {
  assert(n >= 1 && "a spline needs a control point");
  BasisAtParameter out;
  const int p = spline_degree(n);
  out.count = static_cast<std::size_t>(p) + 1;
  if (p == 0) {
    out.first = 0;
    out.weight[0] = 1.0;
    return out;
  }
  if (!(u >= 0.0)) u = 0.0;  // also maps NaN to 0
  u = std::min(u, 1.0);
  const auto pp = static_cast<std::size_t>(p);
  // Knot span: the largest s in [p, n-1] with t_s <= u (the last span is closed at u = 1).
  const std::size_t interior = n - pp;
  std::size_t s = pp + std::min(static_cast<std::size_t>(u * static_cast<double>(interior)), interior - 1);
  out.first = s - pp;

  // Cox-de Boor triangle (The NURBS Book, A2.3) for values and first derivatives.
  double ndu[4][4];
  double left[4], right[4];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knot(s + 1 - static_cast<std::size_t>(j), n, p);
    right[j] = knot(s + static_cast<std::size_t>(j), n, p) - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int r = 0; r <= p; ++r) out.weight[static_cast<std::size_t>(r)] = ndu[r][p];
  // First derivative: p * (N_{r,p-1}/(t_{r+p}-t_r) - N_{r+1,p-1}/(t_{r+p+1}-t_{r+1})).
  for (int r = 0; r <= p; ++r) {
    double d = 0.0;
    if (r >= 1) d += ndu[r - 1][p - 1] / ndu[p][r - 1];
    if (r <= p - 1) d -= ndu[r][p - 1] / ndu[p][r];
    out.derivative[static_cast<std::size_t>(r)] = p * d;
  }
  return out;
}

}  // namespace topomorph
