// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: geometric fitting primitives of deform-to-fit and symmetry propagation.
#include "core/geotopo/fit_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geotopo/deform_to_fit.h"

namespace topomorph {

namespace detail {

// Point of a grid at fractional index coordinates (x along u rows, y along v), clamped.
Vec3 grid_at(std::span<const Vec3> g, std::size_t su, std::size_t sv, double x, double y) {
  x = std::clamp(x, 0.0, static_cast<double>(su - 1));
  y = std::clamp(y, 0.0, static_cast<double>(sv - 1));
  const std::size_t i0 = std::min(static_cast<std::size_t>(x), su > 1 ? su - 2 : 0);
  const std::size_t j0 = std::min(static_cast<std::size_t>(y), sv > 1 ? sv - 2 : 0);
  const std::size_t i1 = std::min(i0 + 1, su - 1), j1 = std::min(j0 + 1, sv - 1);
  const double fx = x - static_cast<double>(i0), fy = y - static_cast<double>(j0);
  const Vec3 a = g[i0 * sv + j0] * (1 - fy) + g[i0 * sv + j1] * fy;
  const Vec3 b = g[i1 * sv + j0] * (1 - fy) + g[i1 * sv + j1] * fy;
  return a * (1 - fx) + b * fx;
}

double param(std::size_t i, std::size_t n) { return n > 1 ? static_cast<double>(i) / static_cast<double>(n - 1) : 0.5; }

Vec3 polyline_centre(std::span<const Vec3> p) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : p) c += x;
  return c / static_cast<double>(std::max<std::size_t>(1, p.size()));
}

double polyline_length(std::span<const Vec3> p) {
  double l = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) l += (p[i] - p[i - 1]).norm();
  return l;
}

// Lengths of a control grid along u (middle v column) and along v (middle u row).
std::pair<double, double> grid_lengths(std::span<const Vec3> g, std::size_t nu, std::size_t nv) {
  double lu = 0.0, lv = 0.0;
  const std::size_t jm = nv / 2, im = nu / 2;
  for (std::size_t i = 1; i < nu; ++i) lu += (g[i * nv + jm] - g[(i - 1) * nv + jm]).norm();
  for (std::size_t j = 1; j < nv; ++j) lv += (g[im * nv + j] - g[im * nv + j - 1]).norm();
  return {lu, lv};
}

// True when the target polyline runs opposite to the source ends (after removing the centres).
bool reversed_ends(const Vec3& sf, const Vec3& sb, const Vec3& sc, const Vec3& tf, const Vec3& tb, const Vec3& tc) {
  const double same = ((sf - sc) - (tf - tc)).squaredNorm() + ((sb - sc) - (tb - tc)).squaredNorm();
  const double flip = ((sf - sc) - (tb - tc)).squaredNorm() + ((sb - sc) - (tf - tc)).squaredNorm();
  return flip < same;
}

// A curve (n controls, current geometry in `out`) takes the shape of polyline `poly`.
void fit_curve(std::span<Vec3> out, std::span<const Vec3> poly) {
  const bool rev = reversed_ends(out.front(), out.back(), polyline_centre(out), poly.front(), poly.back(), polyline_centre(poly));
  resample_grid(poly, poly.size(), 1, out, out.size(), 1, rev, false);
}

// A sheet (nu × nv, current geometry in `out`) collapses onto polyline `poly` along its longer side.
void fit_sheet_to_curve(std::span<Vec3> out, std::size_t nu, std::size_t nv, std::span<const Vec3> poly) {
  const auto [lu, lv] = grid_lengths(out, nu, nv);
  const bool along_u = lu >= lv;
  const Vec3 sc = polyline_centre(out);
  // Ends of the sheet's long direction: the middle iso-line's ends.
  const Vec3 sf = along_u ? grid_at(out, nu, nv, 0, 0.5 * static_cast<double>(nv - 1))
                          : grid_at(out, nu, nv, 0.5 * static_cast<double>(nu - 1), 0);
  const Vec3 sb = along_u ? grid_at(out, nu, nv, static_cast<double>(nu - 1), 0.5 * static_cast<double>(nv - 1))
                          : grid_at(out, nu, nv, 0.5 * static_cast<double>(nu - 1), static_cast<double>(nv - 1));
  const bool rev = reversed_ends(sf, sb, sc, poly.front(), poly.back(), polyline_centre(poly));
  const std::size_t n_along = along_u ? nu : nv, n_across = along_u ? nv : nu;
  const double last = static_cast<double>(poly.size() - 1);
  for (std::size_t k = 0; k < n_along; ++k) {
    double t = param(k, n_along);
    if (rev) t = 1.0 - t;
    const Vec3 p = grid_at(poly, poly.size(), 1, t * last, 0.0);
    for (std::size_t a = 0; a < n_across; ++a) out[along_u ? k * nv + a : a * nv + k] = p;
  }
}

// The iso-line of a sheet part at `across` ∈ [0,1] of its shorter side, running along its longer
// side, sampled at `count` points (ALGORITHM-NOTES "curve↔sheet via the middle iso-line").
void iso_line(const Part& sheet_part, double across, std::size_t count, std::vector<Vec3>& out, bool force_direction,
              bool along_u_forced) {
  const BSplineSheet& s = sheet_part.sheet();
  const auto [lu, lv] = grid_lengths(s.controls(), s.count_u(), s.count_v());
  const bool along_u = force_direction ? along_u_forced : lu >= lv;
  out.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double t = param(k, count);
    out[k] = along_u ? s.point(t, across) : s.point(across, t);
  }
}

// Sheet → sheet (the code's sheet registration): normals aligned, the best of the 8 symmetries of
// the parameter square by corner distance, then bilinear resampling of the target grid. Candidates
// whose corner distance ties the best (within kTieTolerance of it) are told apart by how far the
// whole grid moves (ours): the code took the first in its enumeration, and that order follows the
// two sheets' (u, v) frames, so a plate symmetric under a parameter symmetry was deformed one way
// or the other by how it happened to be parameterised.
void fit_sheet(std::span<Vec3> out, std::size_t nu, std::size_t nv, std::span<const Vec3> tg, std::size_t mu, std::size_t mv) {
  constexpr double kTieTolerance = 1e-9;  // relative to the best corner distance
  auto corner = [](std::span<const Vec3> g, std::size_t su, std::size_t sv, int cu, int cv) {
    return g[(cu ? su - 1 : 0) * sv + (cv ? sv - 1 : 0)];
  };
  const std::span<const Vec3> src(out.data(), out.size());
  const Vec3 sc = polyline_centre(src), tc = polyline_centre(tg);
  Vec3 ns = (corner(src, nu, nv, 1, 1) - corner(src, nu, nv, 0, 0)).cross(corner(src, nu, nv, 0, 1) - corner(src, nu, nv, 1, 0));
  Vec3 nt = (corner(tg, mu, mv, 1, 1) - corner(tg, mu, mv, 0, 0)).cross(corner(tg, mu, mv, 0, 1) - corner(tg, mu, mv, 1, 0));
  Mat3 rot = Mat3::Identity();
  if (ns.norm() > 1e-12 && nt.norm() > 1e-12) {
    if (ns.dot(nt) < 0) nt = -nt;
    rot = Eigen::Quaterniond::FromTwoVectors(nt, ns).toRotationMatrix();
    if (!rot.allFinite()) rot = Mat3::Identity();
  }
  double cost[8];
  double best_cost = std::numeric_limits<double>::infinity();
  for (int sym = 0; sym < 8; ++sym) {
    const bool transpose = (sym & 4) != 0, fu = (sym & 1) != 0, fv = (sym & 2) != 0;
    cost[sym] = 0.0;
    for (int cu = 0; cu < 2; ++cu)
      for (int cv = 0; cv < 2; ++cv) {
        int tu = transpose ? cv : cu, tv = transpose ? cu : cv;
        if (fu) tu = 1 - tu;
        if (fv) tv = 1 - tv;
        const Vec3 t = rot * (corner(tg, mu, mv, tu, tv) - tc) + sc;
        cost[sym] += (corner(src, nu, nv, cu, cv) - t).squaredNorm();
      }
    best_cost = std::min(best_cost, cost[sym]);
  }
  // The target resampled onto the source's nu × nv grid under one symmetry.
  auto resampled = [&](int sym, std::vector<Vec3>& result) {
    const bool transpose = (sym & 4) != 0, fu = (sym & 1) != 0, fv = (sym & 2) != 0;
    result.resize(nu * nv);
    for (std::size_t i = 0; i < nu; ++i)
      for (std::size_t j = 0; j < nv; ++j) {
        double u = param(i, nu), v = param(j, nv);
        if (transpose) std::swap(u, v);
        if (fu) u = 1 - u;
        if (fv) v = 1 - v;
        result[i * nv + j] = grid_at(tg, mu, mv, u * static_cast<double>(mu - 1), v * static_cast<double>(mv - 1));
      }
  };
  const double tie = best_cost + kTieTolerance * best_cost + 1e-300;
  int best = -1;
  double best_move = std::numeric_limits<double>::infinity();
  std::vector<Vec3> result, candidate;
  for (int sym = 0; sym < 8; ++sym) {
    if (!(cost[sym] <= tie)) continue;
    resampled(sym, candidate);
    double move = 0.0;
    for (std::size_t k = 0; k < candidate.size(); ++k) move += (candidate[k] - src[k]).squaredNorm();
    // Exact ties of the whole grid too (a square plate onto a square plate turned 45°) keep the
    // first in the enumeration: the two fits are then the same surface up to the tie.
    if (best < 0 || move < best_move) {
      best = sym;
      best_move = move;
      std::swap(result, candidate);
    }
  }
  if (best < 0) resampled(0, result);  // non-finite corner distances: the identity pairing
  std::copy(result.begin(), result.end(), out.begin());
}

// Fits one instance (current geometry in its controls) to one target part, by kind pair.
void fit_instance(const Part& source_part, std::span<Vec3> controls, const Part& target_part, std::vector<Vec3>& poly) {
  if (source_part.is_curve()) {
    if (target_part.is_curve()) {
      fit_curve(controls, target_part.curve().controls());
    } else {
      iso_line(target_part, 0.5, std::max<std::size_t>(16, controls.size()), poly, false, true);
      fit_curve(controls, poly);
    }
    return;
  }
  const std::size_t nu = source_part.sheet().count_u(), nv = source_part.sheet().count_v();
  if (target_part.is_curve()) {
    fit_sheet_to_curve(controls, nu, nv, target_part.curve().controls());
  } else {
    fit_sheet(controls, nu, nv, target_part.sheet().controls(), target_part.sheet().count_u(), target_part.sheet().count_v());
  }
}

}  // namespace detail

void resample_grid(std::span<const Vec3> from, std::size_t su, std::size_t sv, std::span<Vec3> to, std::size_t du, std::size_t dv,
                   bool reverse_u, bool reverse_v) {
  for (std::size_t i = 0; i < du; ++i)
    for (std::size_t j = 0; j < dv; ++j) {
      double u = detail::param(i, du), v = detail::param(j, dv);
      if (du == 1) u = 0.5;
      if (dv == 1) v = 0.5;
      if (reverse_u) u = 1 - u;
      if (reverse_v) v = 1 - v;
      to[i * dv + j] = detail::grid_at(from, su, sv, u * static_cast<double>(su - 1), v * static_cast<double>(sv - 1));
    }
}

}  // namespace topomorph
