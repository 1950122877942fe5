// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the co-analysis graph of a shape set (thesis §3.6.2, "Comparison with co-analysis": "we
// encode the fine-grained part correspondence between all pairs of shapes into a large
// correspondence matrix"): one node per (shape, part), one weighted link per corresponding part pair,
// built from a stream of pair correspondences in bounded memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/common/ids.h"
#include "core/evaluation/ground_truth.h"

namespace topomorph {

/// The sparse, symmetric part graph: nodes numbered shape by shape (node = first_node(s) + part).
struct PartGraph {
  std::vector<std::size_t> shape_offsets;  ///< n + 1 entries: shape s owns nodes [shape_offsets[s], shape_offsets[s + 1])
  std::vector<std::size_t> link_offsets;   ///< nodes + 1 entries, CSR over `links`
  std::vector<std::uint32_t> links;        ///< neighbour nodes of each node, ascending
  std::vector<double> weights;             ///< weight of each link, > 0 (the same from either end)

  [[nodiscard]] std::size_t shape_count() const { return shape_offsets.empty() ? 0 : shape_offsets.size() - 1; }
  [[nodiscard]] std::size_t node_count() const { return shape_offsets.empty() ? 0 : shape_offsets.back(); }
  [[nodiscard]] std::size_t link_count() const { return links.size() / 2; }  ///< undirected links
  [[nodiscard]] std::size_t node(std::size_t shape, PartId part) const { return shape_offsets[shape] + part.index(); }
  [[nodiscard]] std::size_t shape_of(std::size_t node) const;
  [[nodiscard]] PartId part_of(std::size_t node) const { return PartId(node - shape_offsets[shape_of(node)]); }
};

struct PartGraphOptions {
  /// Links kept per node: its strongest (equal weights: a fixed hash order of the links, so ties do
  /// not all favour the same low-numbered shapes). Bounds memory at nodes × links_per_part whatever
  /// the number of pairs streamed, plus one bit per shape pair (measured at 10⁴ synthetic shapes of
  /// 12 parts: 6·10⁸ part pairs streamed, 2.7·10⁶ links kept). A link survives when either end keeps it.
  std::size_t links_per_part = 32;
};

/// Streams pair correspondences into a PartGraph (the builder of issue 12: add_pair per stored pair,
/// never all correspondences in memory). Each unordered shape pair is added at most once.
/// Thread-safety: one thread at a time.
class PartGraphBuilder {
 public:
  /// \param part_counts  parts of each shape (n entries; a shape may have 0 parts)
  /// \throw InvalidInput when links_per_part = 0 or the node count exceeds 2³² − 1
  explicit PartGraphBuilder(const std::vector<std::size_t>& part_counts, const PartGraphOptions& options = {});

  /// Adds the correspondence of shapes a ≠ b: pairs (part of a, part of b), duplicates ignored. Each
  /// pair (p, q) becomes a link of weight `weight` / √(m_p · m_q), m_p and m_q the numbers of pairs
  /// naming p and q: a part matched to m parts spreads its vote over them, so a one-to-many match
  /// does not outvote the one-to-one matches of other pairs. `weight` says how much this pair's
  /// correspondence is trusted (e.g. a similarity of the two shapes); 1 = all alike.
  /// \throw InvalidInput naming the pair when a or b is out of range, a == b, the pair was added
  ///        before, a part id is out of range, or weight is not finite and > 0
  void add_pair(std::size_t a, std::size_t b, std::span<const PartPair> pairs, double weight = 1.0);

  [[nodiscard]] std::size_t pairs_added() const { return pairs_added_; }
  [[nodiscard]] std::size_t links_streamed() const { return links_streamed_; }  ///< part pairs received

  /// The graph of the kept links. The builder is left empty.
  [[nodiscard]] PartGraph build();

 private:
  struct Link {
    double weight;
    std::uint32_t other;
  };
  void offer(std::size_t node, Link link);

  PartGraphOptions options_;
  std::vector<std::size_t> shape_offsets_;
  std::vector<std::vector<Link>> kept_;  ///< per node: a min-heap of its strongest links (weakest on top)
  std::vector<bool> added_;              ///< per unordered shape pair (canonical index)
  std::size_t pairs_added_ = 0;
  std::size_t links_streamed_ = 0;
};

}  // namespace topomorph
