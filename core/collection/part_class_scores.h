// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: how well part classes of a shape set agree with coarse ground-truth labels (thesis
// §3.6.2, Table 3.2, "per-category precision rates" of co-analysis "with respect to the coarse GT").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/collection/part_graph.h"
#include "core/evaluation/evaluation_table.h"
#include "core/graph/part_labels.h"

namespace topomorph {

/// Scores part classes by the correspondence they imply (the thesis compares co-analysis by the
/// precision of its set correspondence against the coarse ground truth, with pair precision defined
/// as in §3.6.2): for every unordered pair of distinct shapes a, b of the same category, the
/// predicted pairs are M = {(p, q) : class(a, p) = class(b, q)}, the truth is G =
/// ground_truth_pairs(labels a, labels b, Coarse) (equal first label components), and
/// score_pairs(M, G) gives |M ∩ G| / |M| and |M ∩ G| / |G| (an empty M scores 0 against a non-empty
/// G). The table averages them per category (tabulate(): every pair weighs the same within a
/// category, every category the same in the mean row); its `fine` and `coarse` fields both hold
/// these coarse-level scores.
/// \param graph  the set's part graph (for the node numbering); `cluster` one class per node
/// \param labels  per shape, one label per part; `categories` per shape (empty: left out)
/// \throw InvalidInput when the sizes disagree (naming the shape whose label count differs)
[[nodiscard]] EvaluationTable score_part_classes(const PartGraph& graph, const std::vector<std::size_t>& cluster,
                                                 const std::vector<PartLabels>& labels,
                                                 const std::vector<std::string>& categories);

}  // namespace topomorph
