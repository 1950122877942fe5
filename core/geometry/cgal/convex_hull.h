// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: convex hull measures. CGAL stays inside convex_hull.cpp (it costs ~40 s to compile).
#pragma once

#include <vector>

#include "core/common/math.h"

namespace topomorph {

/// Volume of the convex hull of `points` (N × 3, metres), in m³. Coplanar, collinear or fewer than
/// four points give 0 (never NaN). Non-finite points throw InvalidInput.
[[nodiscard]] double convex_hull_volume(const std::vector<Vec3>& points);

}  // namespace topomorph
