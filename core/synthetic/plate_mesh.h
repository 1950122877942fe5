// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a closed plate thickened around a sheet — the surface mesh of a sheet part.
#pragma once

#include <cstddef>

#include "core/geometry/bspline_sheet.h"
#include "core/geometry/triangle_mesh.h"

namespace topomorph {

struct PlateMeshOptions {
  double thickness = 0.02;    ///< total thickness, metres (> 0), half on each side of the sheet
  std::size_t samples_u = 0;  ///< grid samples along u (≥ 2); 0 picks 4–24 from the sheet's size
  std::size_t samples_v = 0;  ///< grid samples along v (≥ 2); 0 picks likewise
};

/// A closed, consistently oriented plate: the sheet sampled on a grid, offset by ±thickness/2 along
/// its unit normal (the sheet's mean normal where it is degenerate), the two faces joined by side
/// strips around the boundary. Vertices: 2·su·sv, metres; faces outward (signed_volume() > 0).
/// \pre options.thickness > 0, samples 0 or ≥ 2 (throws InvalidInput).
[[nodiscard]] TriangleMesh plate_mesh(const BSplineSheet& sheet, const PlateMeshOptions& options = {});

}  // namespace topomorph
