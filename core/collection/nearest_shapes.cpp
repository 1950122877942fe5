// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the k nearest shapes of one shape.
#include "core/collection/nearest_shapes.h"

#include <algorithm>
#include <cmath>

namespace topomorph {

std::vector<Neighbour> nearest_shapes(std::span<const double> row, std::uint32_t self, std::size_t k) {
  std::vector<Neighbour> all;
  for (std::size_t j = 0; j < row.size(); ++j)
    if (j != self && !std::isnan(row[j])) all.push_back({static_cast<std::uint32_t>(j), row[j]});
  const auto nearer = [](const Neighbour& a, const Neighbour& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.shape < b.shape);
  };
  const std::size_t keep = std::min(k, all.size());
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(keep), all.end(), nearer);
  all.resize(keep);
  return all;
}

}  // namespace topomorph
