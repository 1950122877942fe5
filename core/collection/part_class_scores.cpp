// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: scoring part classes against coarse labels.
#include "core/collection/part_class_scores.h"

#include <string>

#include "core/common/errors.h"
#include "core/evaluation/precision_recall.h"

namespace topomorph {

EvaluationTable score_part_classes(const PartGraph& graph, const std::vector<std::size_t>& cluster,
                                   const std::vector<PartLabels>& labels, const std::vector<std::string>& categories) {
  const std::size_t n = graph.shape_count();
  TOPOMORPH_CHECK(cluster.size() == graph.node_count(), "score_part_classes: " + std::to_string(cluster.size()) +
                                                            " classes for " + std::to_string(graph.node_count()) + " part nodes");
  TOPOMORPH_CHECK(labels.size() == n && categories.size() == n, "score_part_classes: " + std::to_string(labels.size()) +
                                                                    " label sets and " + std::to_string(categories.size()) +
                                                                    " categories for " + std::to_string(n) + " shapes");
  for (std::size_t s = 0; s < n; ++s)
    if (labels[s].size() != graph.shape_offsets[s + 1] - graph.shape_offsets[s])
      throw InvalidInput("score_part_classes: shape " + std::to_string(s) + " has " + std::to_string(labels[s].size()) +
                         " labels for " + std::to_string(graph.shape_offsets[s + 1] - graph.shape_offsets[s]) + " parts");
  std::vector<ScoredPair> scored;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      if (categories[a].empty() || categories[a] != categories[b]) continue;
      std::vector<PartPair> predicted;
      for (std::size_t p = 0; p < labels[a].size(); ++p)
        for (std::size_t q = 0; q < labels[b].size(); ++q)
          if (cluster[graph.shape_offsets[a] + p] == cluster[graph.shape_offsets[b] + q])
            predicted.emplace_back(PartId(p), PartId(q));
      const PairScore score = score_pairs(std::move(predicted), ground_truth_pairs(labels[a], labels[b], LabelLevel::Coarse));
      scored.push_back({categories[a], {score, score}, false});
    }
  return tabulate(scored);
}

}  // namespace topomorph
