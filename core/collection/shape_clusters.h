// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: shape clusters of a collection from its distance matrix (issue 12, thesis §5.2 "the
// clustering of shapes with similar structure"): average-linkage agglomerative clustering (UPGMA,
// Sokal & Michener 1958) by the nearest-neighbour-chain algorithm (Murtagh 1983; Müllner 2011,
// "Modern hierarchical, agglomerative clustering algorithms", §3), cut where the mean silhouette
// width (Rousseeuw 1987) is largest, or at a given cluster count or height.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "core/collection/distance_matrix.h"

namespace topomorph {

/// Where the dendrogram is cut.
enum class ClusterCut {
  /// The cluster count k ∈ [2, min(max_clusters, n − 1)] of largest mean silhouette width (ties: the
  /// smaller k). Default.
  Silhouette,
  Count,   ///< exactly `count` clusters
  Height,  ///< keep every merge at average-linkage distance ≤ `height`
};

struct ShapeClusterOptions {
  ClusterCut cut = ClusterCut::Silhouette;
  std::size_t count = 2;          ///< ClusterCut::Count: 1 ≤ count ≤ n
  double height = 0.0;            ///< ClusterCut::Height: ≥ 0, same units as the distances
  std::size_t max_clusters = 20;  ///< ClusterCut::Silhouette: largest k tried
  MissingDistance missing = MissingDistance::LargestFinite;
};

/// One merge of the dendrogram, in the layout of SciPy's linkage matrix: ids below n are shapes,
/// id n + t is the cluster formed by merge t.
struct DendrogramMerge {
  std::size_t a = 0, b = 0;  ///< the merged clusters, a < b
  double height = 0.0;       ///< average distance between them (made monotone: ≥ both children's heights)
  std::size_t size = 0;      ///< shapes in the merged cluster
  bool operator==(const DendrogramMerge&) const = default;
};

struct ShapeClusters {
  std::vector<std::size_t> cluster;  ///< per shape, its cluster 0 .. count − 1, numbered by smallest member
  std::size_t count = 0;
  double silhouette = 0.0;                  ///< mean silhouette width of the cut (0 for one cluster or n singletons)
  std::vector<DendrogramMerge> dendrogram;  ///< n − 1 merges, ascending height (ties: discovery order)
  /// ClusterCut::Silhouette: every k tried with its mean silhouette width, ascending k.
  std::vector<std::pair<std::size_t, double>> silhouette_by_count;
};

/// Average-linkage clustering of the n shapes and the cut of `options`. The silhouette of shape i
/// is (b − a) / max(a, b) with a its mean distance to the rest of its cluster and b the smallest mean
/// distance to another cluster; 0 for a shape alone in its cluster (Rousseeuw 1987).
/// Deterministic: nearest-neighbour ties go to the chain's previous cluster, then the lower index.
/// Cost: O(n²) time and n(n − 1)/2 doubles of working memory for the dendrogram (0.4 GB at
/// n = 10⁴), plus O(n²) per silhouette evaluated.
/// \param d  n × n symmetric distances, n ≥ 1 (n ≥ 3 for ClusterCut::Silhouette)
/// \throw InvalidInput when d is not symmetric, a pair is missing under Reject, count ∉ [1, n],
///        height < 0 or NaN, or max_clusters < 2 for the silhouette cut
[[nodiscard]] ShapeClusters cluster_shapes(const DistanceMatrix& d, const ShapeClusterOptions& options = {});

/// Mean silhouette width of a partition (cluster ids 0 .. count − 1 per shape) under d, missing pairs
/// as `missing` says. \throw InvalidInput when cluster.size() != d.size() or an id has no member
[[nodiscard]] double mean_silhouette(const DistanceMatrix& d, const std::vector<std::size_t>& cluster,
                                     MissingDistance missing = MissingDistance::LargestFinite);

}  // namespace topomorph
