// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: canonical indices of the unordered pairs of n shapes — (0,1), (0,2), ..., (0,n-1),
// (1,2), ... — the all-pairs task ids and the row order of every stored pair table.
#pragma once

#include <cstdint>
#include <utility>

namespace topomorph {

/// n(n-1)/2: the number of unordered pairs of n shapes.
[[nodiscard]] constexpr std::uint64_t pair_count(std::uint64_t n) { return n < 2 ? 0 : n * (n - 1) / 2; }

/// Canonical index of the unordered pair (i, j), i < j < n.
[[nodiscard]] constexpr std::uint64_t pair_index(std::uint64_t i, std::uint64_t j, std::uint64_t n) {
  return i * n - i * (i + 1) / 2 + (j - i - 1);
}

/// Inverse of pair_index (O(log n)). \pre index < pair_count(n)
[[nodiscard]] constexpr std::pair<std::uint32_t, std::uint32_t> pair_at(std::uint64_t index, std::uint64_t n) {
  // Largest i with pair_index(i, i + 1) <= index.
  std::uint64_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const std::uint64_t mid = (lo + hi) / 2;
    if (pair_index(mid, mid + 1, n) <= index)
      lo = mid;
    else
      hi = mid;
  }
  const std::uint64_t j = index - pair_index(lo, lo + 1, n) + lo + 1;
  return {static_cast<std::uint32_t>(lo), static_cast<std::uint32_t>(j)};
}

}  // namespace topomorph
