// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: indexed triangle meshes (a part's surface) and their measures.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/common/math.h"

namespace topomorph {

/// An indexed triangle mesh. vertices: V × 3, metres; faces: F × 3 zero-based vertex indices.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;

  [[nodiscard]] bool empty() const { return vertices.empty(); }
  [[nodiscard]] double area() const;
  /// Signed volume enclosed (divergence theorem); meaningful for closed, consistently oriented meshes.
  [[nodiscard]] double signed_volume() const;
  [[nodiscard]] Box3 bounding_box() const { return topomorph::bounding_box(vertices); }
  void transform(const Affine3& map);

  bool operator==(const TriangleMesh&) const = default;
};

/// Deterministic surface samples: every vertex, then `count` area-proportional points placed by a
/// low-discrepancy sequence (no RNG, so the same mesh always gives the same samples).
/// Returns vertices.size() + count points (count points alone if the mesh has no faces' area).
[[nodiscard]] std::vector<Vec3> sample_surface(const TriangleMesh& mesh, std::size_t count);

}  // namespace topomorph
