// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: Hausdorff distances between point sets (exact, brute force with early break).
#pragma once

#include <span>

#include "core/common/math.h"

namespace topomorph {

/// Directed Hausdorff distance max over a in A of min over b in B of |a − b|.
/// \param a, b  point sets (n × 3 and m × 3, metres).
/// \return metres; 0 when A is empty, +infinity when B is empty and A is not.
/// Exact: the early-break scan of Taha & Hanbury (2015) only skips points that cannot raise the
/// maximum; it starts each scan at the previous point's nearest neighbour, which is fast for
/// spatially coherent inputs such as sampled curves and sheets.
[[nodiscard]] double directed_hausdorff(std::span<const Vec3> a, std::span<const Vec3> b);

/// Symmetric Hausdorff distance: the larger of both directed distances (metres). 0 when both sets
/// are empty, +infinity when exactly one is.
[[nodiscard]] double hausdorff(std::span<const Vec3> a, std::span<const Vec3> b);

}  // namespace topomorph
