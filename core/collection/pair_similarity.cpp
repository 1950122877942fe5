// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: pair similarity weights of the co-analysis part graph.
#include "core/collection/pair_similarity.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/common/errors.h"

namespace topomorph {

double PairSimilarity::operator()(double distance) const {
  if (!std::isfinite(distance)) return 0.0;
  return std::exp(-distance / scale);
}

PairSimilarity pair_similarity(const DistanceMatrix& d, std::span<const std::size_t> members) {
  for (std::size_t m : members)
    if (m >= d.size())
      throw InvalidInput("pair_similarity: member " + std::to_string(m) + " outside the " + std::to_string(d.size()) + " shapes");
  std::vector<double> within;
  within.reserve(members.size() < 2 ? 0 : members.size() * (members.size() - 1) / 2);
  for (std::size_t a = 0; a < members.size(); ++a)
    for (std::size_t b = a + 1; b < members.size(); ++b) {
      const double v = d(members[a], members[b]);
      if (!std::isnan(v)) within.push_back(v);
    }
  if (within.empty()) return {};
  const auto middle = within.begin() + static_cast<std::ptrdiff_t>(within.size() / 2);
  std::nth_element(within.begin(), middle, within.end());
  return {std::max(*middle, 1e-12)};
}

}  // namespace topomorph
