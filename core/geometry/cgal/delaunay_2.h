// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the Delaunay triangulation of points in the plane. CGAL stays inside delaunay_2.cpp (a
// CGAL translation unit costs ~40 s to compile).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "core/common/math.h"

namespace topomorph {

/// The edges of a planar Delaunay triangulation.
struct DelaunayEdges {
  /// Index pairs (a, b), a < b, ascending, each once: the finite edges of the triangulation.
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  /// Per point, the point that stands for it: itself, or the lowest index of the points at exactly
  /// the same position (those share one vertex and only the representative has edges).
  std::vector<std::size_t> representative;
};

/// Delaunay triangulation of `points` (N × 2) with CGAL's Delaunay_triangulation_2 under exact
/// predicates (Epick). Fewer than two distinct positions give no edges; collinear points give the
/// chain of consecutive points along their line. Degenerate (co-circular) sets are resolved by CGAL's
/// symbolic perturbation, so the result is deterministic for a given input.
/// \throw InvalidInput naming the first non-finite point
[[nodiscard]] DelaunayEdges delaunay_edges(const std::vector<Vec2>& points);

}  // namespace topomorph
