// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: how well a distance matrix ranks shapes of a labelled collection (issue 12, "a
// distance that ranks shapes well"): nearest-neighbour category accuracy and precision at k.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/collection/distance_matrix.h"

namespace topomorph {

struct RetrievalOptions {
  std::size_t k = 5;  ///< neighbours of precision at k (P@k)
};

/// Scores of the queries of one category (or of all queries).
struct CategoryRetrieval {
  std::string category;
  std::size_t queries = 0;
  double nearest_accuracy = 0.0;  ///< share of queries whose nearest other shape has their category (1-NN)
  double precision_at_k = 0.0;    ///< mean over queries of (same-category shapes among the k nearest) / k
  bool operator==(const CategoryRetrieval&) const = default;
};

struct RetrievalScore {
  std::vector<CategoryRetrieval> categories;  ///< in order of first appearance
  CategoryRetrieval all;                      ///< category "all": means over every query (micro average)
  /// Per shape, its nearest other shape (ties: lower index), or size() when it has no finite distance.
  std::vector<std::size_t> nearest;
};

/// Ranks, for every labelled shape i (the query), the other shapes j by d(i, j) ascending (ties:
/// lower j first; missing pairs are never retrieved) and scores the ranking against `categories`:
/// 1-NN accuracy and precision at k. The denominator of P@k is always k, so a query with fewer than
/// k retrievable shapes, or a category of fewer than k + 1 shapes, cannot reach 1. Shapes with an
/// empty category are retrieved (and count as wrong) but are not queries.
/// \param d  n × n distances (row i is query i's distances; need not be symmetric)
/// \param categories  one label per shape (n entries)
/// \throw InvalidInput when categories.size() != n, or k = 0
[[nodiscard]] RetrievalScore score_retrieval(const DistanceMatrix& d, const std::vector<std::string>& categories,
                                             const RetrievalOptions& options = {});

}  // namespace topomorph
