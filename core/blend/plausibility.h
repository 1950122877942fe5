// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the implausibility filters of thesis §4.4.6 with its hard thresholds, and the code's
// scores (ORIGINAL-CODE-FACTS §3.4: 1 / (1 + max Δ) per criterion) for ranking.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/common/math.h"

namespace topomorph {

/// Thresholds as fractions of ℓ, the mean bounding-box diagonal of source and target (thesis §4.4.6).
struct PlausibilityThresholds {
  double symmetric_input = 0.05;  ///< an input is globally mirror-symmetric below this deviation
  double global_symmetry = 0.1;   ///< an in-between is rejected above this deviation (when both inputs are symmetric)
  double group_symmetry = 0.05;   ///< a present symmetry group is broken above this deviation
  double contact = 0.05;          ///< a contact of both inputs is broken above this distance
};

/// Deviations of one in-between, in units of ℓ, and the verdict of each filter.
struct PlausibilityScores {
  double global_symmetry = 0.0;  ///< Hausdorff distance to its mirror image (0 when not checked)
  double group_symmetry = 0.0;   ///< worst re-estimated group symmetry deviation (0 when none checked)
  double contact = 0.0;          ///< worst contact deviation from its blended offset (0 when none checked)
  bool global_checked = false;   ///< both inputs are mirror-symmetric, so the in-between must be
  std::uint32_t groups_checked = 0;
  std::uint32_t contacts_checked = 0;
  bool global_rejected = false;
  bool group_rejected = false;
  bool contact_rejected = false;

  [[nodiscard]] bool is_plausible() const { return !global_rejected && !group_rejected && !contact_rejected; }
  /// 1 / (1 + deviation) per criterion (the code's scorer), and their minimum.
  [[nodiscard]] double global_score() const { return 1.0 / (1.0 + global_symmetry); }
  [[nodiscard]] double group_score() const { return 1.0 / (1.0 + group_symmetry); }
  [[nodiscard]] double contact_score() const { return 1.0 / (1.0 + contact); }
  [[nodiscard]] double score() const;
  bool operator==(const PlausibilityScores&) const = default;
};

/// A mirror plane through `point` with unit `normal`; `deviation` in metres.
struct MirrorPlane {
  Vec3 normal = Vec3::UnitX();
  Vec3 point = Vec3::Zero();
  double deviation = 0.0;
};

namespace detail {

/// max over q of min over r of |q − r| (the directed Hausdorff distance of the sparse queries to the
/// dense references); stops early once the result is known to exceed `stop_above`. Metres.
[[nodiscard]] double directed_hausdorff(std::span<const Vec3> queries, std::span<const Vec3> references,
                                        double stop_above = 1e300);

/// Directed Hausdorff distance of `queries` to the mirror image of `references` in the plane.
[[nodiscard]] double mirror_deviation(std::span<const Vec3> queries, std::span<const Vec3> references, const Vec3& normal,
                                      const Vec3& point);

/// A point set sorted along the coordinate axis of its largest extent, for nearest-point searches
/// that skip every point whose distance along that axis alone already exceeds the best found. The
/// skip is exact: a rounded squared distance is never below its rounded squared axis term, so the
/// searches return bit for bit what a full scan returns. Reusable: assign() keeps the buffers.
class AxisSortedPoints {
 public:
  /// Replaces the set (O(n log n)).
  void assign(std::span<const Vec3> points);
  [[nodiscard]] bool empty() const { return points_.empty(); }
  /// min over the set of |q − r|², or stops at the first value ≤ `enough` (returning it): a caller
  /// maximising over queries needs no smaller value than its current maximum. `hint` (any value at
  /// first) is tried first and becomes the index of the nearest point found: successive queries
  /// along a part find their neighbour at once.
  [[nodiscard]] double nearest_squared(const Vec3& q, double enough, std::size_t& hint) const;

 private:
  int axis_ = 0;
  bool linear_ = false;       // non-finite points: unsorted, scanned in full
  std::vector<double> keys_;  // points_[i][axis_], ascending
  std::vector<Vec3> points_;
  std::vector<std::pair<double, std::size_t>> order_;  // sorting scratch
};

/// mirror_deviation against a sorted reference set: the same value, without scanning every
/// reference for every query.
[[nodiscard]] double mirror_deviation(std::span<const Vec3> queries, const AxisSortedPoints& references, const Vec3& normal,
                                      const Vec3& point);

/// The best mirror plane parallel to the up axis z (horizontal normal, through the centroid of the
/// references): normal angles every 3° over [0°, 180°), then refined to 0.25° around the best.
[[nodiscard]] MirrorPlane best_vertical_mirror(std::span<const Vec3> queries, std::span<const Vec3> references);

/// Reflection group of two members (thesis §4.4.6): the plane is the perpendicular bisector of the
/// members' barycentres; symmetric Hausdorff distance of one member to the other's mirror image, or
/// of the members to each other when that is smaller (members that coincide, as clones at the start of
/// a split, are symmetric about any plane through them while their bisector plane is arbitrary).
/// Metres.
[[nodiscard]] double reflection_deviation(std::span<const Vec3> queries_a, std::span<const Vec3> refs_a,
                                          std::span<const Vec3> queries_b, std::span<const Vec3> refs_b);

/// Rotation group of ≥ 3 members: the axis through the centroid of the barycentres, normal to their
/// best-fit plane; members ordered by angle about it; the worst symmetric Hausdorff distance between a
/// member turned by 2πk/n and the k-th next, for the best k ≤ n/2 (k = 1 for a regular arrangement,
/// a half turn for four legs on a rectangle). Metres.
[[nodiscard]] double rotation_deviation(const std::vector<std::span<const Vec3>>& queries,
                                        const std::vector<std::span<const Vec3>>& refs);

}  // namespace detail
}  // namespace topomorph
