// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: nearest-neighbour accuracy and precision at k of a distance matrix.
#include "core/collection/retrieval_scores.h"

#include <algorithm>
#include <cmath>

#include "core/common/errors.h"

namespace topomorph {

RetrievalScore score_retrieval(const DistanceMatrix& d, const std::vector<std::string>& categories,
                               const RetrievalOptions& options) {
  const std::size_t n = d.size();
  TOPOMORPH_CHECK(categories.size() == n,
                  "score_retrieval: " + std::to_string(categories.size()) + " categories for " + std::to_string(n) + " shapes");
  TOPOMORPH_CHECK(options.k > 0, "score_retrieval: k must be at least 1");
  RetrievalScore out;
  out.all.category = "all";
  out.nearest.assign(n, n);
  std::vector<std::size_t> order;
  std::vector<double> hits, precision;  // per category index: Σ 1-NN hits, Σ P@k
  for (std::size_t i = 0; i < n; ++i) {
    order.clear();
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && !d.is_missing(i, j)) order.push_back(j);
    const std::size_t top = std::min(order.size(), options.k);
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(top), order.end(),
                      [&](std::size_t a, std::size_t b) { return d(i, a) < d(i, b) || (d(i, a) == d(i, b) && a < b); });
    if (!order.empty()) out.nearest[i] = order.front();
    if (categories[i].empty()) continue;
    auto it = std::find_if(out.categories.begin(), out.categories.end(),
                           [&](const CategoryRetrieval& c) { return c.category == categories[i]; });
    if (it == out.categories.end()) {
      out.categories.push_back({.category = categories[i]});
      hits.push_back(0.0);
      precision.push_back(0.0);
      it = out.categories.end() - 1;
    }
    const auto c = static_cast<std::size_t>(it - out.categories.begin());
    std::size_t same = 0;
    for (std::size_t r = 0; r < top; ++r) same += categories[order[r]] == categories[i] ? 1 : 0;
    const double nn = (!order.empty() && categories[order.front()] == categories[i]) ? 1.0 : 0.0;
    const double pk = static_cast<double>(same) / static_cast<double>(options.k);
    ++it->queries;
    hits[c] += nn;
    precision[c] += pk;
    ++out.all.queries;
    out.all.nearest_accuracy += nn;
    out.all.precision_at_k += pk;
  }
  for (std::size_t c = 0; c < out.categories.size(); ++c) {
    const auto q = static_cast<double>(out.categories[c].queries);
    out.categories[c].nearest_accuracy = hits[c] / q;
    out.categories[c].precision_at_k = precision[c] / q;
  }
  if (out.all.queries > 0) {
    out.all.nearest_accuracy /= static_cast<double>(out.all.queries);
    out.all.precision_at_k /= static_cast<double>(out.all.queries);
  }
  return out;
}

}  // namespace topomorph
