// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: Hausdorff distances between point sets.
#include "core/baseline/hausdorff.h"

#include <cmath>
#include <limits>

namespace topomorph {

double directed_hausdorff(std::span<const Vec3> a, std::span<const Vec3> b) {
  if (a.empty()) return 0.0;
  if (b.empty()) return std::numeric_limits<double>::infinity();
  // Squared distances throughout; one square root at the end.
  double max_sq = 0.0;
  std::size_t start = 0;  // nearest neighbour of the previous point of A
  for (const Vec3& p : a) {
    double min_sq = std::numeric_limits<double>::infinity();
    std::size_t nearest = start;
    for (std::size_t k = 0; k < b.size(); ++k) {
      const std::size_t j = (start + k) % b.size();
      const double d = (p - b[j]).squaredNorm();
      if (d < min_sq) {
        min_sq = d;
        nearest = j;
        if (min_sq <= max_sq) break;  // p cannot raise the maximum any more
      }
    }
    start = nearest;
    if (min_sq > max_sq) max_sq = min_sq;
  }
  return std::sqrt(max_sq);
}

double hausdorff(std::span<const Vec3> a, std::span<const Vec3> b) {
  if (a.empty() && b.empty()) return 0.0;
  if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
  return std::max(directed_hausdorff(a, b), directed_hausdorff(b, a));
}

}  // namespace topomorph
