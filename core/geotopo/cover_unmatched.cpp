// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: coverage completion of unmatched target parts.
#include "core/geotopo/cover_unmatched.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace topomorph {
namespace {

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection §5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a;  // degenerate triangle: its corner is as good as any point
  return a + (vb / denom) * ab + (vc / denom) * ac;
}

Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return a;
  return a + std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) * ab;
}

// A part's abstraction as a fine sample grid (a polyline for a curve, a triangulated grid for a
// sheet); distances are to the grid cells around the nearest grid point, which on these smooth
// parts is the closest point to well under a millimetre at unit height, at a fraction of the cost
// of a spline projection.
class FineSurface {
 public:
  static constexpr std::size_t kCurveSamples = 33;
  static constexpr std::size_t kSheetSamples = 17;

  explicit FineSurface(const Part& part)
      : points_(part.sample(part.is_curve() ? kCurveSamples : kSheetSamples)), side_(part.is_curve() ? 0 : kSheetSamples) {}

  [[nodiscard]] double distance(const Vec3& p) const {
    std::size_t k = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < points_.size(); ++i)
      if (const double d = (points_[i] - p).squaredNorm(); d < best) {
        best = d;
        k = i;
      }
    if (side_ == 0) {  // polyline: the two segments at the nearest point
      if (k > 0) best = std::min(best, (closest_on_segment(p, points_[k - 1], points_[k]) - p).squaredNorm());
      if (k + 1 < points_.size()) best = std::min(best, (closest_on_segment(p, points_[k], points_[k + 1]) - p).squaredNorm());
      return std::sqrt(best);
    }
    const std::size_t i = k / side_, j = k % side_;  // u-major grid
    for (std::size_t a = i > 0 ? i - 1 : i; a <= i && a + 1 < side_; ++a)
      for (std::size_t b = j > 0 ? j - 1 : j; b <= j && b + 1 < side_; ++b) {
        const Vec3& p00 = points_[a * side_ + b];
        const Vec3& p01 = points_[a * side_ + b + 1];
        const Vec3& p10 = points_[(a + 1) * side_ + b];
        const Vec3& p11 = points_[(a + 1) * side_ + b + 1];
        best = std::min(best, (closest_on_triangle(p, p00, p10, p11) - p).squaredNorm());
        best = std::min(best, (closest_on_triangle(p, p00, p11, p01) - p).squaredNorm());
      }
    return std::sqrt(best);
  }

 private:
  std::vector<Vec3> points_;
  std::size_t side_;  // grid side for sheets, 0 for curves
};

// Maps points of one prepared shape onto another's box: box-relative coordinates are kept (flat
// axes map to the middle).
struct BoxMap {
  Box3 from, to;
  [[nodiscard]] Vec3 operator()(const Vec3& p) const {
    Vec3 q;
    for (int k = 0; k < 3; ++k) {
      const double size = from.max()[k] - from.min()[k];
      const double u = size > 1e-9 ? (p[k] - from.min()[k]) / size : 0.5;
      q[k] = to.min()[k] + u * (to.max()[k] - to.min()[k]);
    }
    return q;
  }
};

}  // namespace

std::vector<std::pair<PartId, PartId>> cover_unmatched_targets(const ShapeSamples& source, const ShapeSamples& target,
                                                               std::span<const PartId> unmatched, double max_distance) {
  std::vector<std::pair<PartId, PartId>> out;
  if (max_distance <= 0.0) return out;
  const BoxMap onto_source{target.graph().bounding_box(), source.graph().bounding_box()};
  const double max_single = 2.5 * max_distance;
  std::vector<Vec3> mapped;
  std::vector<std::optional<FineSurface>> fine(source.graph().parts.size());  // built on first use
  for (const PartId t : unmatched) {
    mapped.clear();
    for (const Vec3& x : target.original_samples(t)) mapped.push_back(onto_source(x));
    if (mapped.empty()) continue;
    Box3 reach;
    for (const Vec3& q : mapped) reach.extend(q);
    PartId best;
    double best_mean = max_distance;
    for (const PartId s : source.graph().parts.ids()) {
      const Part& part = source.graph().parts[s];
      // Cheap reject: the part's box must come within max_single of every mapped sample.
      const Box3 box = part.bounding_box();
      if (box.exteriorDistance(reach) > max_single) continue;
      if (std::any_of(mapped.begin(), mapped.end(), [&](const Vec3& q) { return box.exteriorDistance(q) > max_single; }))
        continue;
      std::optional<FineSurface>& surface = fine[s.index()];
      if (!surface) surface.emplace(part);
      double sum = 0.0;
      bool rejected = false;
      for (const Vec3& q : mapped) {
        const double d = surface->distance(q);
        sum += d;
        if (d > max_single || sum > best_mean * static_cast<double>(mapped.size())) {
          rejected = true;
          break;
        }
      }
      if (rejected) continue;
      const double mean = sum / static_cast<double>(mapped.size());
      if (mean <= best_mean) {
        best_mean = mean;
        best = s;
      }
    }
    if (best.is_valid()) out.emplace_back(best, t);
  }
  return out;
}

}  // namespace topomorph
