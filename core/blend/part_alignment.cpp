// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: point correspondence inside matched parts.
#include "core/blend/part_alignment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "core/blend/spline_fit.h"

namespace topomorph {
namespace {

constexpr std::size_t kCompareSamples = 16;
constexpr std::size_t kIsoCandidates = 9;  // across ∈ {0, 1/8, …, 1}

double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

Vec3 mean_of(std::span<const Vec3> p) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : p) c += x;
  return p.empty() ? c : Vec3(c / static_cast<double>(p.size()));
}

// True when pairing the target's ends crosswise with the source's fits better (centres removed).
bool crosswise(const Vec3& s0, const Vec3& s1, const Vec3& sc, const Vec3& t0, const Vec3& t1, const Vec3& tc) {
  const double same = ((s0 - sc) - (t0 - tc)).squaredNorm() + ((s1 - sc) - (t1 - tc)).squaredNorm();
  const double cross = ((s0 - sc) - (t1 - tc)).squaredNorm() + ((s1 - sc) - (t0 - tc)).squaredNorm();
  return cross < same;
}

double mean_sample_distance(const PartGeometry& a, const PartGeometry& b) {
  const std::size_t e = std::holds_alternative<BSplineCurve>(a) ? kCompareSamples : 6;
  const std::vector<Vec3> sa = std::visit([e](const auto& g) { return g.sample(e); }, a);
  const std::vector<Vec3> sb = std::visit([e](const auto& g) { return g.sample(e); }, b);
  double total = 0.0;
  for (std::size_t i = 0; i < sa.size(); ++i) total += (sa[i] - sb[i]).norm();
  return total / static_cast<double>(sa.size());
}

// The controls of `grid` (nu × nv) seen through a square symmetry: out(i, j) = grid(to_input(i, j)).
std::vector<Vec3> apply_symmetry(const std::vector<Vec3>& grid, std::size_t nu, std::size_t nv, const CoordMap& map,
                                 std::size_t& out_u, std::size_t& out_v) {
  out_u = map.swap_uv ? nv : nu;
  out_v = map.swap_uv ? nu : nv;
  std::vector<Vec3> out(out_u * out_v);
  for (std::size_t i = 0; i < out_u; ++i)
    for (std::size_t j = 0; j < out_v; ++j) {
      std::size_t a = map.flip_u ? out_u - 1 - i : i;
      std::size_t b = map.flip_v ? out_v - 1 - j : j;
      if (map.swap_uv) std::swap(a, b);
      out[i * out_v + j] = grid[a * nv + b];
    }
  return out;
}

struct IsoChoice {
  bool along_u = true;
  double across = 0.5;
  bool reversed = false;  // the curve runs opposite to the iso-line
};

// The sheet iso-line closest to the curve (mean squared distance of corresponding samples, either
// orientation): the thesis' "curve along either parametric direction that best aligns with c".
IsoChoice best_iso_line(const BSplineSheet& sheet, const BSplineCurve& curve) {
  const std::vector<Vec3> cs = curve.sample(kCompareSamples);
  IsoChoice best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int dir = 0; dir < 2; ++dir) {
    for (std::size_t k = 0; k < kIsoCandidates; ++k) {
      const double across = static_cast<double>(k) / static_cast<double>(kIsoCandidates - 1);
      double forward = 0.0, backward = 0.0;
      for (std::size_t j = 0; j < kCompareSamples; ++j) {
        const double t = static_cast<double>(j) / static_cast<double>(kCompareSamples - 1);
        const Vec3 p = dir == 0 ? sheet.point(t, across) : sheet.point(across, t);
        forward += (p - cs[j]).squaredNorm();
        backward += (p - cs[kCompareSamples - 1 - j]).squaredNorm();
      }
      const double cost = std::min(forward, backward);
      if (cost < best_cost - 1e-15) {
        best_cost = cost;
        best = {dir == 0, across, backward < forward};
      }
    }
  }
  return best;
}

}  // namespace

PartCoord CoordMap::to_common(PartCoord c, bool input_is_curve) const {
  if (sheet_to_curve) {
    const double along = along_u ? c.u : c.v;
    double u = clamp01(along);
    if (flip_u) u = 1.0 - u;
    return {u, 0.0};
  }
  if (input_is_curve) {
    double u = u1 > u0 ? clamp01((c.u - u0) / (u1 - u0)) : 0.0;
    if (flip_u) u = 1.0 - u;
    return {u, 0.0};
  }
  double a = swap_uv ? c.v : c.u, b = swap_uv ? c.u : c.v;
  if (flip_u) a = 1.0 - a;
  if (flip_v) b = 1.0 - b;
  return {clamp01(a), clamp01(b)};
}

PartCoord CoordMap::to_input(PartCoord c, bool input_is_curve) const {
  if (sheet_to_curve) {
    double along = flip_u ? 1.0 - c.u : c.u;
    along = clamp01(along);
    return along_u ? PartCoord{along, across} : PartCoord{across, along};
  }
  if (input_is_curve) {
    const double u = flip_u ? 1.0 - c.u : c.u;
    return {u0 + (u1 - u0) * clamp01(u), 0.0};
  }
  double a = flip_u ? 1.0 - c.u : c.u, b = flip_v ? 1.0 - c.v : c.v;
  if (swap_uv) std::swap(a, b);
  return {clamp01(a), clamp01(b)};
}

PartGeometry with_controls(const PartGeometry& g, std::vector<Vec3> controls) {
  if (std::holds_alternative<BSplineCurve>(g)) return BSplineCurve(std::move(controls));
  const BSplineSheet& s = std::get<BSplineSheet>(g);
  return BSplineSheet(s.count_u(), s.count_v(), std::move(controls));
}

AlignedPartPair align_parts(const Part& source, const Part& target, CurvePiece piece) {
  AlignedPartPair out;
  const bool piece_range = source.is_curve() && piece.count > 1;
  if (piece_range) {
    out.source_map.u0 = static_cast<double>(piece.index) / static_cast<double>(piece.count);
    out.source_map.u1 = static_cast<double>(piece.index + 1) / static_cast<double>(piece.count);
  }
  if (source.is_curve() && target.is_curve()) {
    const BSplineCurve& s = source.curve();
    const BSplineCurve& t = target.curve();
    const std::size_t source_count = piece_range ? (s.control_count() + piece.count - 1) / piece.count : s.control_count();
    const std::size_t n = std::max({source_count, t.control_count(), std::size_t{4}});
    std::vector<Vec3> sc = detail::refit_curve(s, n, out.source_map.u0, out.source_map.u1);
    std::vector<Vec3> tc = detail::refit_curve(t, n);
    if (crosswise(sc.front(), sc.back(), mean_of(sc), tc.front(), tc.back(), mean_of(tc))) {
      std::reverse(tc.begin(), tc.end());
      out.target_map.flip_u = true;
    }
    out.source = BSplineCurve(std::move(sc));
    out.target = BSplineCurve(std::move(tc));
  } else if (!source.is_curve() && !target.is_curve()) {
    const BSplineSheet& s = source.sheet();
    const BSplineSheet& t = target.sheet();
    // Best of the 8 symmetries of the parameter square by corner distance, centres removed.
    const Vec3 scen = mean_of(s.controls()), tcen = mean_of(t.controls());
    const std::array<Vec3, 4> corners_s{s.point(0, 0), s.point(0, 1), s.point(1, 0), s.point(1, 1)};
    double best_cost = std::numeric_limits<double>::infinity();
    CoordMap best;
    for (int sym = 0; sym < 8; ++sym) {
      CoordMap m;
      m.swap_uv = (sym & 4) != 0;
      m.flip_u = (sym & 1) != 0;
      m.flip_v = (sym & 2) != 0;
      double cost = 0.0;
      for (int k = 0; k < 4; ++k) {
        const PartCoord common{static_cast<double>(k >> 1), static_cast<double>(k & 1)};
        const PartCoord in = m.to_input(common, false);
        cost += ((corners_s[static_cast<std::size_t>(k)] - scen) - (t.point(in.u, in.v) - tcen)).squaredNorm();
      }
      if (cost < best_cost - 1e-15) {
        best_cost = cost;
        best = m;
      }
    }
    out.target_map = best;
    std::size_t tu = 0, tv = 0;
    const std::vector<Vec3> turned = apply_symmetry(t.controls(), t.count_u(), t.count_v(), best, tu, tv);
    const BSplineSheet t2(tu, tv, turned);
    const std::size_t nu = std::max(s.count_u(), tu), nv = std::max(s.count_v(), tv);
    out.source = BSplineSheet(nu, nv, detail::refit_sheet(s, nu, nv));
    out.target = BSplineSheet(nu, nv, detail::refit_sheet(t2, nu, nv));
  } else if (!source.is_curve()) {
    // Sheet → curve: the source sheet is replaced by its iso-line closest to the target curve.
    const BSplineSheet& s = source.sheet();
    const BSplineCurve& t = target.curve();
    const IsoChoice iso = best_iso_line(s, t);
    out.source_map.sheet_to_curve = true;
    out.source_map.along_u = iso.along_u;
    out.source_map.across = iso.across;
    const std::size_t along = iso.along_u ? s.count_u() : s.count_v();
    const std::size_t n = std::max({along, t.control_count(), std::size_t{4}});
    std::vector<Vec3> tc = detail::refit_curve(t, n);
    if (iso.reversed) {
      std::reverse(tc.begin(), tc.end());
      out.target_map.flip_u = true;
    }
    out.source = BSplineCurve(detail::refit_iso_line(s, iso.along_u, iso.across, n));
    out.target = BSplineCurve(std::move(tc));
  } else {
    // Curve → sheet: the target sheet is replaced by its iso-line closest to the source curve.
    const BSplineCurve& s = source.curve();
    const BSplineSheet& t = target.sheet();
    const BSplineCurve piece_curve(
        detail::refit_curve(s, std::max<std::size_t>(4, s.control_count()), out.source_map.u0, out.source_map.u1));
    const IsoChoice iso = best_iso_line(t, piece_curve);
    out.target_map.sheet_to_curve = true;
    out.target_map.along_u = iso.along_u;
    out.target_map.across = iso.across;
    out.target_map.flip_u = iso.reversed;
    const std::size_t along = iso.along_u ? t.count_u() : t.count_v();
    const std::size_t n = std::max({along, piece_curve.control_count(), std::size_t{4}});
    std::vector<Vec3> tc = detail::refit_iso_line(t, iso.along_u, iso.across, n);
    if (iso.reversed) std::reverse(tc.begin(), tc.end());
    out.source = BSplineCurve(detail::refit_curve(s, n, out.source_map.u0, out.source_map.u1));
    out.target = BSplineCurve(std::move(tc));
  }
  out.mean_distance = mean_sample_distance(out.source, out.target);
  return out;
}

}  // namespace topomorph
