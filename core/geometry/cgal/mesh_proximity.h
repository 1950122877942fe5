// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: closest points on, and inside tests against, a triangle mesh (an AABB tree built
// once). CGAL stays inside mesh_proximity.cpp (it costs ~40 s to compile).
#pragma once

#include <memory>

#include "core/geometry/triangle_mesh.h"

namespace topomorph {

/// The point of a mesh nearest to a query.
struct ClosestPoint {
  Vec3 point = Vec3::Zero();  ///< on the mesh, metres
  double distance = 0.0;      ///< |query − point|, metres
};

/// Proximity queries against one mesh, precomputed once (geometry-central's solver style).
/// Immutable after construction: many threads may query one object at once.
class MeshProximity {
 public:
  /// \pre mesh has ≥ 1 face, finite vertices, face indices in range (throws InvalidInput).
  explicit MeshProximity(const TriangleMesh& mesh);
  ~MeshProximity();
  MeshProximity(MeshProximity&&) noexcept;
  MeshProximity& operator=(MeshProximity&&) noexcept;
  MeshProximity(const MeshProximity&) = delete;
  MeshProximity& operator=(const MeshProximity&) = delete;

  /// The closest point of the mesh to p (finite).
  [[nodiscard]] ClosestPoint closest(const Vec3& p) const;
  /// True when p is inside the closed mesh: the majority of three rays in fixed, non-axis
  /// directions cross it an odd number of times (robust to a ray grazing an edge). Meaningful for
  /// closed meshes only.
  [[nodiscard]] bool contains(const Vec3& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace topomorph
