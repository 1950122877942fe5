// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the global vertical reflection symmetry of a point set.
#include "core/baseline/vertical_reflection.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/baseline/hausdorff.h"
#include "core/common/errors.h"

namespace topomorph {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 normal_at(double angle) { return {std::cos(angle), std::sin(angle), 0.0}; }

/// Deviation of the set from its mirror image in the plane at `angle`. One directed distance is
/// enough: mirroring is an isometric involution, so both directions are equal.
class Deviation {
 public:
  Deviation(std::span<const Vec3> points, const Vec3& centre) : points_(points), centre_(centre), mirrored_(points.size()) {}
  double operator()(double angle) {
    const Vec3 n = normal_at(angle);
    for (std::size_t i = 0; i < points_.size(); ++i) mirrored_[i] = reflect(points_[i], centre_, n);
    return directed_hausdorff(points_, mirrored_);
  }

 private:
  std::span<const Vec3> points_;
  Vec3 centre_;
  std::vector<Vec3> mirrored_;
};

struct Candidate {
  double angle;
  double deviation;
};

/// Turn about z that brings the plane's normal to ±x: 0 at angle 0 or π, largest at π/2.
double turn_to_x(double angle) { return std::min(angle, kPi - angle); }

}  // namespace

VerticalReflection detect_vertical_reflection(std::span<const Vec3> points, const VerticalReflectionOptions& options) {
  TOPOMORPH_CHECK(options.angle_steps >= 4, "vertical reflection: angle_steps must be at least 4");
  VerticalReflection out;
  if (points.empty()) return out;
  Box3 box;
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : points) {
    TOPOMORPH_CHECK(is_finite(p), "vertical reflection: a point is not finite");
    box.extend(p);
    centroid += p;
  }
  centroid /= static_cast<double>(points.size());
  out.point = centroid;
  const double diagonal = box.diagonal().norm();
  if (!(diagonal > 1e-12)) return out;  // point-like: every plane through it mirrors it exactly

  Deviation deviation(points, centroid);
  const std::size_t n = options.angle_steps;
  const double step = kPi / static_cast<double>(n);
  std::vector<double> coarse(n);
  for (std::size_t i = 0; i < n; ++i) coarse[i] = deviation(step * static_cast<double>(i));

  // Local minima of the coarse scan (the angle domain is a circle: π ≡ 0), lowest first.
  std::vector<Candidate> minima;
  for (std::size_t i = 0; i < n; ++i) {
    const double prev = coarse[(i + n - 1) % n], next = coarse[(i + 1) % n];
    if (coarse[i] <= prev && coarse[i] <= next) minima.push_back({step * static_cast<double>(i), coarse[i]});
  }
  std::stable_sort(minima.begin(), minima.end(),
                   [](const Candidate& a, const Candidate& b) { return a.deviation < b.deviation; });
  if (minima.size() > 8) minima.resize(8);

  // Golden-section refinement within one coarse step either side; the coarse value stays when the
  // refinement finds nothing better (the deviation is only roughly unimodal near a minimum).
  const double golden = (std::sqrt(5.0) - 1.0) / 2.0;
  for (Candidate& c : minima) {
    double lo = c.angle - step, hi = c.angle + step;
    double x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
    double f1 = deviation(x1), f2 = deviation(x2);
    for (int it = 0; it < 24; ++it) {
      if (f1 <= f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - golden * (hi - lo);
        f1 = deviation(x1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + golden * (hi - lo);
        f2 = deviation(x2);
      }
    }
    const double x = f1 <= f2 ? x1 : x2, f = std::min(f1, f2);
    if (f < c.deviation) c = {x, f};
    c.angle = std::fmod(std::fmod(c.angle, kPi) + kPi, kPi);  // back into [0, π)
  }

  double best = minima.front().deviation;
  for (const Candidate& c : minima) best = std::min(best, c.deviation);
  const Candidate* chosen = nullptr;
  for (const Candidate& c : minima) {
    if (c.deviation > best + options.tie_tolerance * diagonal) continue;
    if (chosen == nullptr || turn_to_x(c.angle) < turn_to_x(chosen->angle) - 1e-12 ||
        (std::abs(turn_to_x(c.angle) - turn_to_x(chosen->angle)) <= 1e-12 && c.angle < chosen->angle))
      chosen = &c;
  }
  out.angle = chosen->angle;
  out.normal = normal_at(chosen->angle);
  out.deviation = chosen->deviation;
  out.relative_deviation = chosen->deviation / diagonal;
  out.is_symmetric = out.relative_deviation < options.symmetric_deviation;
  return out;
}

}  // namespace topomorph
