// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a signed function sampled on a grid from oriented surface points — the implicit that
// CGAL's mesher turns into the reconstructed part surface (reconstruct_part.h).
#pragma once

#include <cstddef>
#include <vector>

#include "core/common/math.h"
#include "core/geometry/cgal/surface_reconstruction.h"

namespace topomorph {

struct PointImplicitOptions {
  double cell = 0.0;   ///< grid node spacing, metres (> 0)
  double width = 0.0;  ///< kernel width σ, metres (> 0): the support radius is 2σ
  /// Memory guard: when the grid would exceed this many nodes, the cell grows until it fits
  /// (about 30 bytes per node while building, 4 kept: 4 M nodes ≈ 120 MB at the peak).
  std::size_t max_nodes = std::size_t{1} << 22;
};

/// An implicit moving-least-squares function of oriented points (Kolluri 2008 / Shen et al. 2004,
/// "IMLS"), restricted to the nearest points: at each grid node x, with d_i = |x − p_i| and d_min
/// the nearest point's distance, f(x) = Σ w_i n_i·(x − p_i) / Σ w_i over the points with
/// d_i < d_min + σ, w_i = (1 − d_i²/(2σ)²)⁴ (1 − ((d_i − d_min)/σ)²)², so f ≈ the signed distance
/// to the points' surface (negative inside, where the normals point away) without plain IMLS's
/// leak past sharp edges (each face's plane extended beyond a thin plate's rim). Nodes that no point reaches take the sign of
/// the nearest reached node (breadth-first, so a sampling gap is closed, not flooded) and the
/// value ±2σ; the grid reaches 2σ + 2 cells beyond the points, so its outer layer is outside.
/// Inside specks below 1% of the largest inside component are cleared and enclosed outside
/// pockets filled (a part is solid). points, normals: N × 3 (metres; unit normals pointing
/// outward). Work O(N·(2σ/cell)³ + nodes).
/// \pre points.size() == normals.size() ≥ 1, all finite; cell, width > 0 (throws InvalidInput).
[[nodiscard]] GridImplicit point_implicit(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                          const PointImplicitOptions& options);

}  // namespace topomorph
