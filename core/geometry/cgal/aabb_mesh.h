// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a triangle mesh prepared for ray casts and closest-point queries. CGAL's AABB tree
// stays inside aabb_mesh.cpp (its headers cost ~40 s per translation unit).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/common/math.h"
#include "core/geometry/triangle_mesh.h"

namespace topomorph {

/// A copy of a triangle mesh under a CGAL AABB tree of its faces that have area. Built once;
/// every query is const and may run from many threads at once (the tree and its closest-point
/// search structure are built eagerly in the constructor, never lazily in a query).
class AabbMesh {
 public:
  /// A ray's intersection with the mesh.
  struct Hit {
    double distance = 0.0;   ///< along the ray, metres (the ray direction is normalised)
    std::uint32_t face = 0;  ///< index into the input mesh's faces
  };
  /// The point of the mesh closest to a query point.
  struct Closest {
    Vec3 point = Vec3::Zero();
    std::uint32_t face = 0;         ///< index into the input mesh's faces
    double squared_distance = 0.0;  ///< m²
  };

  /// \pre every vertex finite, every face index < vertices.size(), at least one face with area.
  /// \throw InvalidInput naming the first offending vertex or face (no part name is known here;
  /// callers that know it check first).
  explicit AabbMesh(const TriangleMesh& mesh);
  ~AabbMesh();
  AabbMesh(AabbMesh&&) noexcept;
  AabbMesh& operator=(AabbMesh&&) noexcept;
  AabbMesh(const AabbMesh&) = delete;
  AabbMesh& operator=(const AabbMesh&) = delete;

  /// First intersection of the ray origin + s·direction, s ≥ 0 (direction need not be unit and
  /// must not be zero); nullopt when the ray misses. A ray running inside a face's plane hits it at
  /// the entry point closest to the origin.
  [[nodiscard]] std::optional<Hit> first_hit(const Vec3& origin, const Vec3& direction) const;
  /// Closest point of the mesh to p.
  [[nodiscard]] Closest closest(const Vec3& p) const;
  /// Unit normal of face f ((v1 − v0) × (v2 − v0), normalised; zero for a face without area).
  [[nodiscard]] const Vec3& face_normal(std::uint32_t f) const { return normals_[f]; }
  [[nodiscard]] std::size_t face_count() const { return normals_.size(); }

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
  std::vector<Vec3> normals_;
};

}  // namespace topomorph
