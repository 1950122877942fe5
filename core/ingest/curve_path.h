// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the polyline through the middle of a part that its curve is fitted to — from a curve
// skeleton, or from slabs along the principal axis when there is no usable skeleton.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/common/math.h"
#include "core/geometry/cgal/skeletonize.h"

namespace topomorph {

/// A polyline (P × 3, metres). A closed path repeats its first point at the end.
struct CurvePath {
  std::vector<Vec3> points;
  bool closed = false;
};

/// Length of the polyline, metres.
[[nodiscard]] double path_length(const CurvePath& path);

/// `count` ≥ 2 points evenly spaced by arc length from the first to the last point.
/// \pre path has ≥ 1 point (a single point is repeated).
[[nodiscard]] std::vector<Vec3> resample_path(const CurvePath& path, std::size_t count);

/// The main path of a skeleton, on its longest connected piece: the loop, when pruning every
/// dangling branch leaves one simple cycle holding at least half of the piece's length (a wheel
/// rim), started at its lowest point (least z, then x, y) and run towards the neighbour of larger
/// x; otherwise the longest shortest path (the graph diameter by two Dijkstra sweeps). nullopt
/// when the skeleton has no edge.
[[nodiscard]] std::optional<CurvePath> skeleton_path(const CurveSkeleton& skeleton);

/// The fallback path for meshes the skeleton cannot take (open, non-manifold, too coarse): the
/// samples cut into equal slabs across their principal axis (`slabs`, fewer when there are under 40
/// samples a slab, at least 4), one point per non-empty slab (its centroid, then smoothed by two
/// passes of 1-2-1 averaging), the first and last moved out to the extreme samples along the axis.
/// Straight and gently bent parts only. \pre samples is non-empty.
[[nodiscard]] CurvePath principal_axis_path(const std::vector<Vec3>& samples, std::size_t slabs = 16);

/// Lengthens an open path at both ends, along its end tangents (over the last tenth of its length),
/// to the farthest sample within the part's cross-section there (within twice the median distance
/// of the nearby samples from the tangent line): a contracted skeleton stops about one radius short
/// of the part's tips. Closed paths are left alone.
void extend_path_ends(CurvePath& path, const std::vector<Vec3>& samples);

}  // namespace topomorph
