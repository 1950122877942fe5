// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a triangle surface for every part, for pictures: its mesh when it has one, otherwise a
// tube around its curve or a plate over its sheet.
#pragma once

#include <cstddef>

#include "core/geometry/triangle_mesh.h"
#include "core/graph/part.h"

namespace topomorph {

struct PartSurfaceOptions {
  bool use_meshes = true;           ///< a part's loaded mesh wins over its abstraction
  double tube_radius = 0.01;        ///< metres, > 0
  std::size_t tube_sides = 10;      ///< >= 3
  std::size_t curve_segments = 24;  ///< segments along a curve, >= 1
  std::size_t sheet_samples = 12;   ///< samples per sheet direction, >= 2
};

/// The part's surface (vertices V × 3 metres, faces F × 3).
/// - mesh (use_meshes and a non-empty mesh): that mesh, unchanged;
/// - curve: a closed tube of `tube_radius` around it — rings of `tube_sides` vertices at
///   `curve_segments` + 1 parameters, oriented by parallel transport (no twist where the curve is
///   straight or its curvature flips), capped at both ends;
/// - sheet: a single-sided plate over its sheet_samples² grid (pictures shade both sides alike).
/// \throw InvalidInput when an option is out of range
[[nodiscard]] TriangleMesh part_surface(const Part& part, const PartSurfaceOptions& options = {});

}  // namespace topomorph
