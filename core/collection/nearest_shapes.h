// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the k nearest shapes of one shape by a distance row.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace topomorph {

struct Neighbour {
  std::uint32_t shape = 0;
  double distance = 0.0;
  bool operator==(const Neighbour&) const = default;
};

/// The `k` shapes nearest to shape `self` by `row` (its distances to every shape; NaN = unknown,
/// skipped; `self` itself skipped), nearest first, ties by shape id. O(n log k).
[[nodiscard]] std::vector<Neighbour> nearest_shapes(std::span<const double> row, std::uint32_t self, std::size_t k);

}  // namespace topomorph
