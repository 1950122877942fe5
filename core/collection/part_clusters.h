// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: part classes of a shape set by Markov clustering of its part graph (thesis §3.6.2:
// "extracting from the matrix a sparse correspondence via graph clustering. Each cluster represents
// a set of parts which are strongly connected by the correspondence"). The method is MCL, the Markov
// Cluster algorithm of van Dongen (2000, "Graph Clustering by Flow Simulation", PhD thesis, Utrecht).
#pragma once

#include <cstddef>
#include <vector>

#include "core/collection/part_graph.h"

namespace topomorph {

/// MCL parameters (van Dongen 2000 §9 and the mcl program's defaults where they apply).
struct MarkovClusteringOptions {
  /// r: entrywise power of each inflation step; larger = finer classes. The mcl program's 2.0
  /// splits the sparse top-k part graph of a large set into fragments of a few parts (6,893 classes
  /// for 72 planted ones at 2,000 synthetic shapes, tests/bench/analyze_bench scale), 1.6 recovers
  /// the planted classes there and on the default benchmark (seed 2026) loses 0.03 of precision.
  double inflation = 1.6;
  double self_loop = 1.0;        ///< loop weight added to every node, × its strongest link (mcl's default loops)
  double prune_below = 1e-4;     ///< after expansion, column entries below this are dropped (mcl -P 10000)
  std::size_t max_entries = 64;  ///< and at most this many of the largest are kept per column (mcl -S)
  std::size_t max_iterations = 100;
  double tolerance = 1e-9;  ///< converged when no entry changes by more than this in an iteration
};

struct PartClusters {
  std::vector<std::size_t> cluster;  ///< per graph node, its class 0 .. count − 1, numbered by smallest node
  std::size_t count = 0;
  std::size_t iterations = 0;
  bool converged = false;
};

/// Markov clustering: the column-stochastic flow matrix of the graph (links plus self-loops) is
/// alternately expanded (squared: flow along paths of two links) and inflated (entries raised to the
/// power r and columns renormalised: strong flow strengthened, weak flow starved) until it stops
/// changing; each node then flows to its attractors, and the classes are the connected groups of
/// nodes and attractors. Isolated nodes are classes of their own. Columns are pruned after each
/// expansion (prune_below, max_entries; ties keep the lower row) to keep the matrix sparse, and so
/// are the flow matrix's columns (a part many others link to keeps only its strongest links):
/// O(nodes · max_entries²) per iteration, O(nodes · max_entries) memory.
/// Deterministic: sums run in a fixed order and no step depends on threads.
/// \throw InvalidInput when inflation ≤ 1, self_loop < 0, prune_below ∉ [0, 1), max_entries = 0
[[nodiscard]] PartClusters cluster_parts(const PartGraph& graph, const MarkovClusteringOptions& options = {});

}  // namespace topomorph
