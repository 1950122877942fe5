// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a closed tube swept around a curve — the surface mesh of a curve part.
#pragma once

#include <cstddef>

#include "core/geometry/bspline_curve.h"
#include "core/geometry/triangle_mesh.h"

namespace topomorph {

struct TubeMeshOptions {
  double radius = 0.01;    ///< tube radius, metres (> 0)
  std::size_t sides = 12;  ///< vertices around each ring (≥ 3)
  std::size_t rings = 0;   ///< rings along the curve (≥ 2); 0 picks 8–48 from the curve's length / radius
  /// Rounded ends: over this fraction of the parameter range at each end (0 ≤ taper ≤ 0.5) the
  /// radius narrows along a quarter ellipse to end_ratio · radius (a fuselage's nose and tail cone).
  double end_taper = 0.0;
  double end_ratio = 0.3;  ///< radius at the very ends relative to `radius`, in (0, 1]
};

/// A closed, consistently oriented tube around `curve`: `rings` circles of `sides` vertices on
/// rotation-minimising (parallel-transport) frames at uniform parameters, each end closed by a fan
/// around a centre vertex. Vertices: rings·sides + 2, metres; faces outward (signed_volume() > 0).
/// \pre options.radius > 0, sides ≥ 3, rings == 0 or ≥ 2, 0 ≤ end_taper ≤ 0.5, 0 < end_ratio ≤ 1
/// (throws InvalidInput).
[[nodiscard]] TriangleMesh tube_mesh(const BSplineCurve& curve, const TubeMeshOptions& options = {});

}  // namespace topomorph
