// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the mean-curvature-flow curve skeleton of a closed mesh (Tagliasacchi et al. 2012,
// thesis §4.4.1 [113]). CGAL stays inside skeletonize.cpp (it costs ~40 s to compile).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/geometry/triangle_mesh.h"

namespace topomorph {

/// A curve skeleton: a graph of points with, per skeleton point, the input mesh vertices that
/// contracted onto it.
struct CurveSkeleton {
  std::vector<Vec3> points;                               ///< K × 3, metres
  std::vector<std::array<std::uint32_t, 2>> edges;        ///< pairs of indices into points
  std::vector<std::vector<std::uint32_t>> mesh_vertices;  ///< K lists of input vertex indices
};

/// CGAL::Mean_curvature_flow_skeletonization parameters (CGAL's names and defaults, except that
/// medial centring is off by default: it costs a Voronoi diagram per iteration, and the abstraction
/// is refitted afterwards anyway).
struct SkeletonizeOptions {
  double quality_speed_tradeoff = 0.1;  ///< w_H: larger contracts faster, less smoothly
  bool medially_centered = false;       ///< pull the skeleton towards the medial axis (slow)
  double medial_speed_tradeoff = 0.2;   ///< w_M, when medially_centered
  std::size_t max_iterations = 500;     ///< contraction iterations at most
  double area_variation_factor = 1e-4;  ///< convergence: relative area change per iteration
  /// Edges shorter than this fraction of the bounding-box diagonal collapse during contraction.
  double min_edge_length_ratio = 0.002;
};

/// The curve skeleton of `mesh`.
/// \pre mesh is a closed (no border), manifold triangle mesh with finite vertices and ≥ 4 faces.
/// \throw InvalidInput when it is not (empty, non-manifold edges or vertices, borders, or a face
/// that cannot be added), or when CGAL fails on it; the message says which.
[[nodiscard]] CurveSkeleton skeletonize(const TriangleMesh& mesh, const SkeletonizeOptions& options = {});

}  // namespace topomorph
