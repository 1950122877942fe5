// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what a part mesh is like before it is abstracted — usable at all, closed, manifold.
#pragma once

#include <optional>
#include <string>

#include "core/geometry/triangle_mesh.h"

namespace topomorph {

/// Measured facts about one mesh (counts, then topology over the faces whose indices are valid).
struct MeshCheck {
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t non_finite_vertices = 0;
  std::size_t bad_indices = 0;         ///< faces naming a missing vertex
  std::size_t degenerate_faces = 0;    ///< zero area or a repeated corner
  std::size_t border_edges = 0;        ///< edges used by one face
  std::size_t non_manifold_edges = 0;  ///< edges used by more than two faces, or twice the same way
  double area = 0.0;                   ///< m²
  double diagonal = 0.0;               ///< bounding-box diagonal, metres
  /// Closed and manifold: every edge is used by exactly two faces, once in each direction, which is
  /// what the mean-curvature-flow skeleton needs (CGAL's "triangle mesh without borders").
  [[nodiscard]] bool is_closed_manifold() const {
    return faces > 0 && border_edges == 0 && non_manifold_edges == 0 && bad_indices == 0;
  }
};

/// Counts the facts above. Never throws.
[[nodiscard]] MeshCheck check_mesh(const TriangleMesh& mesh);

/// Why a mesh cannot be abstracted at all, or nullopt: no vertices, no faces, a non-finite vertex,
/// a face naming a missing vertex, zero total area, or a bounding box of zero size.
[[nodiscard]] std::optional<std::string> unusable_reason(const MeshCheck& check);

}  // namespace topomorph
