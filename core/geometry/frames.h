// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: orthonormal frames from a tangent and a bending hint.
#pragma once

#include "core/common/math.h"
#include "core/geometry/bspline_curve.h"

namespace topomorph {

/// Any unit vector perpendicular to v (v need not be unit; a zero v gives +x).
[[nodiscard]] Vec3 any_perpendicular(const Vec3& v);

/// Frame with the given tangent direction; the normal is the part of `bend` perpendicular to the
/// tangent, or any perpendicular when `bend` is (nearly) parallel or zero.
[[nodiscard]] CurveFrame frame_from_tangent(const Vec3& tangent, const Vec3& bend);

}  // namespace topomorph
