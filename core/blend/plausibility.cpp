// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the implausibility filters.
#include "core/blend/plausibility.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace topomorph {

double PlausibilityScores::score() const { return std::min({global_score(), group_score(), contact_score()}); }

namespace detail {
namespace {

Vec3 mirror(const Vec3& x, const Vec3& n, const Vec3& p) { return x - 2.0 * (x - p).dot(n) * n; }

Vec3 mean_of(std::span<const Vec3> p) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : p) c += x;
  return p.empty() ? c : Vec3(c / static_cast<double>(p.size()));
}

// min over r of |q − r|², scanning from references[hint] round to references[hint − 1] and stopping
// at the first value ≤ enough; hint becomes the index of the smallest value seen.
double nearest_from(const Vec3& q, std::span<const Vec3> references, std::size_t& hint, double enough) {
  const std::size_t n = references.size();
  if (hint >= n) hint = 0;
  double best2 = std::numeric_limits<double>::infinity();
  std::size_t best = hint;
  for (std::size_t k = 0, i = hint; k < n; ++k, i = i + 1 == n ? 0 : i + 1) {
    const double d2 = (q - references[i]).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best = i;
      if (best2 <= enough) break;
    }
  }
  hint = best;
  return best2;
}

double symmetric_hausdorff(std::span<const Vec3> qa, std::span<const Vec3> ra, std::span<const Vec3> qb,
                           std::span<const Vec3> rb) {
  return std::max(directed_hausdorff(qa, rb), directed_hausdorff(qb, ra));
}

}  // namespace

double directed_hausdorff(std::span<const Vec3> queries, std::span<const Vec3> references, double stop_above) {
  // Early exit in the inner loop: once a query is closer to some reference than the current maximum,
  // it cannot raise the maximum (Taha & Hanbury 2015's EARLYBREAK). Each scan starts at the reference
  // nearest to the previous query (neighbouring samples have neighbouring nearest points), which only
  // changes how soon the exit comes: the minimum over all references is the same.
  double worst2 = 0.0;
  const double stop2 = stop_above * stop_above;
  std::size_t hint = 0;
  for (const Vec3& q : queries) {
    const double best2 = nearest_from(q, references, hint, worst2);
    if (best2 > worst2) {
      worst2 = best2;
      if (worst2 > stop2) break;
    }
  }
  return std::sqrt(worst2);
}

double mirror_deviation(std::span<const Vec3> queries, std::span<const Vec3> references, const Vec3& normal, const Vec3& point) {
  double worst2 = 0.0;
  std::size_t hint = 0;
  for (const Vec3& q0 : queries)  // |m(q) − r| = |q − m(r)|: mirror the query instead
    worst2 = std::max(worst2, nearest_from(mirror(q0, normal, point), references, hint, worst2));
  return std::sqrt(worst2);
}

void AxisSortedPoints::assign(std::span<const Vec3> points) {
  points_.clear();
  keys_.clear();
  linear_ = false;
  if (points.empty()) return;
  Vec3 lo = points[0], hi = points[0];
  bool finite = true;
  for (const Vec3& p : points) {
    finite = finite && p.allFinite();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  linear_ = !finite;
  if (linear_) {  // non-finite points (an in-between that blew up) cannot be ordered: a full scan
    points_.assign(points.begin(), points.end());
    return;
  }
  const Vec3 extent = hi - lo;
  const int axis = extent.x() >= extent.y() ? (extent.x() >= extent.z() ? 0 : 2) : (extent.y() >= extent.z() ? 1 : 2);
  if (axis == axis_ && order_.size() == points.size()) {
    // The same layout as the last set (the next in-between of a path): its order is nearly right, and
    // an insertion sort fixes it in about linear time. Any order of equal keys serves the searches.
    // A set laid out otherwise (as many points, other parts) is sorted afresh once the shifts exceed
    // a few per point.
    for (auto& [key, i] : order_) key = points[i][axis_];
    std::size_t shifts = 0;
    const std::size_t budget = 8 * order_.size();
    for (std::size_t k = 1; k < order_.size() && shifts <= budget; ++k) {
      const auto item = order_[k];
      std::size_t m = k;
      for (; m > 0 && order_[m - 1].first > item.first; --m) order_[m] = order_[m - 1];
      shifts += k - m;
      order_[m] = item;
    }
    if (shifts > budget) std::sort(order_.begin(), order_.end());
  } else {
    axis_ = axis;
    order_.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) order_[i] = {points[i][axis_], i};
    std::sort(order_.begin(), order_.end());
  }
  keys_.reserve(points.size());
  points_.reserve(points.size());
  for (const auto& [key, i] : order_) {
    keys_.push_back(key);
    points_.push_back(points[i]);
  }
}

double AxisSortedPoints::nearest_squared(const Vec3& q, double enough, std::size_t& hint) const {
  if (linear_) return nearest_from(q, points_, hint, enough);
  // First the point nearest to the previous query (hint), then outward from q's place along the axis,
  // alternating sides; a side ends once its axis term alone reaches the best squared distance (every
  // further point on it is at least as far).
  const auto n = static_cast<std::ptrdiff_t>(keys_.size());
  double best2 = std::numeric_limits<double>::infinity();
  if (hint < keys_.size()) {
    best2 = (q - points_[hint]).squaredNorm();
    if (best2 <= enough) return best2;
  }
  const double key = q[axis_];
  std::ptrdiff_t up = std::lower_bound(keys_.begin(), keys_.end(), key) - keys_.begin();
  std::ptrdiff_t down = up - 1;
  const auto visit = [&](std::ptrdiff_t i) {
    const double d2 = (q - points_[static_cast<std::size_t>(i)]).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      hint = static_cast<std::size_t>(i);
    }
    return best2 <= enough;
  };
  while (up < n || down >= 0) {
    if (up < n) {
      const double dk = keys_[static_cast<std::size_t>(up)] - key;
      if (dk * dk >= best2)
        up = n;
      else if (visit(up++))
        return best2;
    }
    if (down >= 0) {
      const double dk = key - keys_[static_cast<std::size_t>(down)];
      if (dk * dk >= best2)
        down = -1;
      else if (visit(down--))
        return best2;
    }
  }
  return best2;
}

double mirror_deviation(std::span<const Vec3> queries, const AxisSortedPoints& references, const Vec3& normal,
                        const Vec3& point) {
  double worst2 = 0.0;
  std::size_t hint = std::numeric_limits<std::size_t>::max();
  for (const Vec3& q0 : queries) worst2 = std::max(worst2, references.nearest_squared(mirror(q0, normal, point), worst2, hint));
  return std::sqrt(worst2);
}

MirrorPlane best_vertical_mirror(std::span<const Vec3> queries, std::span<const Vec3> references) {
  MirrorPlane best;
  best.point = mean_of(references);
  best.point.z() = 0.0;
  best.deviation = std::numeric_limits<double>::infinity();
  const auto normal_at = [](double degrees) {
    const double a = degrees * std::numbers::pi / 180.0;
    return Vec3(std::cos(a), std::sin(a), 0.0);
  };
  AxisSortedPoints sorted;
  sorted.assign(references);
  double best_angle = 0.0;
  for (int k = 0; k < 60; ++k) {
    const double angle = 3.0 * k;
    const double d = mirror_deviation(queries, sorted, normal_at(angle), best.point);
    if (d < best.deviation) {
      best.deviation = d;
      best_angle = angle;
    }
  }
  const double coarse = best_angle;
  for (int k = -12; k <= 12; ++k) {
    const double angle = coarse + 0.25 * k;
    const double d = mirror_deviation(queries, sorted, normal_at(angle), best.point);
    if (d < best.deviation) {
      best.deviation = d;
      best_angle = angle;
    }
  }
  best.normal = normal_at(best_angle);
  return best;
}

double reflection_deviation(std::span<const Vec3> qa, std::span<const Vec3> ra, std::span<const Vec3> qb,
                            std::span<const Vec3> rb) {
  const Vec3 ba = mean_of(ra), bb = mean_of(rb);
  const Vec3 d = ba - bb;
  // Members that (nearly) coincide are symmetric about any plane through them, but their bisector
  // plane is then arbitrary: their distance to each other is the deviation in that case.
  const double together = symmetric_hausdorff(qa, ra, qb, rb);
  if (d.norm() < 1e-9) return together;
  const Vec3 n = d.normalized(), p = 0.5 * (ba + bb);
  return std::min(together, std::max(mirror_deviation(qa, rb, n, p), mirror_deviation(qb, ra, n, p)));
}

double rotation_deviation(const std::vector<std::span<const Vec3>>& queries, const std::vector<std::span<const Vec3>>& refs) {
  const std::size_t n = refs.size();
  std::vector<Vec3> bary(n);
  Vec3 c = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    bary[i] = mean_of(refs[i]);
    c += bary[i];
  }
  c /= static_cast<double>(n);
  Mat3 cov = Mat3::Zero();
  for (const Vec3& b : bary) cov += (b - c) * (b - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
  const Vec3 axis = pca.eigenvectors().col(0).normalized();
  const Vec3 e1 = pca.eigenvectors().col(2).normalized();
  const Vec3 e2 = axis.cross(e1);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<double> angle(n);
  for (std::size_t i = 0; i < n; ++i) angle[i] = std::atan2((bary[i] - c).dot(e2), (bary[i] - c).dot(e1));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return angle[a] < angle[b]; });
  // The turn by k/n of a full turn taking each member onto the k-th next: k = 1 for a regular
  // arrangement, k = n/2 for a rectangle of four legs (symmetric under a half turn only). The best k
  // is the group's re-estimated rotation.
  double best = std::numeric_limits<double>::infinity();
  std::vector<Vec3> turned_q, turned_r;
  for (std::size_t k = 1; k <= n / 2; ++k) {
    const Mat3 r =
        Eigen::AngleAxisd(2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n), axis).toRotationMatrix();
    double worst = 0.0;
    for (std::size_t m = 0; m < n && worst < best; ++m) {
      const std::size_t i = order[m], j = order[(m + k) % n];
      turned_q.clear();
      turned_r.clear();
      for (const Vec3& x : queries[i]) turned_q.push_back(c + r * (x - c));
      for (const Vec3& x : refs[i]) turned_r.push_back(c + r * (x - c));
      worst = std::max(worst, symmetric_hausdorff(turned_q, turned_r, queries[j], refs[j]));
    }
    best = std::min(best, worst);
  }
  return best;
}

}  // namespace detail
}  // namespace topomorph
