// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: closed surfaces from implicit functions and oriented points (CGAL Mesh_3 and CGAL's
// Poisson surface reconstruction). CGAL stays inside surface_reconstruction.cpp and
// poisson_reconstruction.cpp (each costs ~40-60 s and ~1.6 GB to compile).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "core/common/math.h"
#include "core/geometry/triangle_mesh.h"

namespace topomorph {

/// A scalar function sampled on a regular grid, possibly rotated: negative inside the surface,
/// positive outside, trilinear between nodes, and positive (outside) beyond the grid. Node
/// (i, j, k) sits at origin + axes·(cell·(i, j, k)) and is stored at values[i + dims[0]·(j + dims[1]·k)].
struct GridImplicit {
  Vec3 origin = Vec3::Zero();         ///< metres
  Mat3 axes = Mat3::Identity();       ///< the grid's axes as columns: orthonormal, right-handed
  double cell = 0.0;                  ///< node spacing, metres (> 0)
  std::array<std::size_t, 3> dims{};  ///< nodes per axis (each ≥ 2)
  std::vector<float> values;          ///< dims[0]·dims[1]·dims[2] values, metres (signed distances)

  /// Trilinear value at p; the grid's outermost layer of nodes must be positive (checked by
  /// mesh_implicit_surface), and points beyond the grid read as that layer does: outside.
  [[nodiscard]] double value(const Vec3& p) const;
  /// Position of node (i, j, k), metres.
  [[nodiscard]] Vec3 node(std::size_t i, std::size_t j, std::size_t k) const {
    return origin + axes * (cell * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)));
  }
  /// The axis-aligned box around the nodes (world axes).
  [[nodiscard]] Box3 box() const;
};

/// Size and shape bounds of the surface triangles (CGAL Mesh_3 facet criteria, the Surface_mesher's
/// for Poisson). All lengths in metres.
struct SurfaceMeshingCriteria {
  double facet_angle = 25.0;     ///< lower bound on every facet angle, degrees (≤ 30 guarantees termination)
  double facet_size = 0.0;       ///< upper bound on the radius of each facet's surface Delaunay ball (> 0)
  double facet_distance = 0.0;   ///< upper bound on the distance of a facet's circumcentre to the surface (> 0)
  double relative_error = 5e-4;  ///< precision of surface intersections relative to the box diagonal
  /// Bound on the mesher's vertex count (memory and time guard); when reached the surface is
  /// finished at the current, coarser state (still closed). 0 = no bound.
  std::size_t max_vertices = 200000;
};

/// Meshes the zero set of `implicit` with CGAL Mesh_3 (surface facets only, no cell refinement,
/// the manifold topology option, sequential): a closed 2-manifold (every edge in exactly two
/// faces), each face oriented with its normal pointing outward (to positive values).
/// The mesher starts from surface points on grid edges whose ends differ in sign, in clusters
/// (such edges at every other node within two nodes of a centre, so a plate three cells thin is
/// seen from both sides): one centre at the first crossing of every connected inside region (no
/// piece is missed) and 8 spread evenly over all crossings. CGAL's random start points are never used,
/// so the result is deterministic. Vertices are numbered in the order the faces first reach them.
/// Returns an empty mesh when the function is positive everywhere.
/// \pre dims ≥ 2 each, cell > 0, values.size() matches and finite, outer node layer positive,
/// criteria lengths > 0 (throws InvalidInput).
[[nodiscard]] TriangleMesh mesh_implicit_surface(const GridImplicit& implicit, const SurfaceMeshingCriteria& criteria);

/// CGAL's Poisson surface reconstruction (Kazhdan et al. 2006 as CGAL implements it: an implicit
/// function on a refined Delaunay triangulation of the points, solved with Eigen's conjugate
/// gradient, meshed with CGAL's Surface_mesher under `criteria` and the manifold tag): the thesis'
/// and the authors' choice (thesis §4.4.5). points and normals: N × 3 (metres; unit normals pointing
/// outward). Returns a closed, outward-oriented mesh, or an empty mesh when the solver fails.
/// Much slower than mesh_implicit_surface; kept for comparison (tests/bench/reconstruction_bench).
/// \pre points.size() == normals.size() ≥ 8, all finite (throws InvalidInput).
[[nodiscard]] TriangleMesh poisson_surface(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                           const SurfaceMeshingCriteria& criteria);

}  // namespace topomorph
