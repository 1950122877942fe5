// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one analysis run over a result store (`topomorph analyze`; issue 12) — the store
// streamed row by row, the core analyses run on what it yields, the results written into
// RESULTS/analysis/ (storage/analysis_store.h). Glue only: every algorithm is in core/collection.
#pragma once

#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/collection/collection_distance.h"
#include "core/collection/part_clusters.h"
#include "core/collection/part_graph.h"
#include "core/collection/shape_clusters.h"
#include "core/collection/transitive_correspondence.h"
#include "core/collection/uncovered_share.h"

namespace topomorph::engine {

/// How the co-analysis groups shapes into the sets whose parts are clustered together.
enum class PartSets {
  Auto,      ///< one set per category when categories are known (thesis Table 3.2), else the whole collection
  Category,  ///< one set per category (shapes without one form a set of their own); needs categories
  All,       ///< the whole collection as one set
};

struct AnalysisRunOptions {
  std::filesystem::path results;
  /// Analyses to run (storage::schema::kAnalysis* names); empty = all. Medoids need the shape
  /// clusters (per-cluster medoids), so they bring "clusters" along.
  std::vector<std::string> analyses;
  CollectionDistanceOptions distance{};  ///< the distance every analysis uses (default: covered, λ 0.5)
  CoverageRule coverage = CoverageRule::Balanced;
  /// k of k-medoids; 0 = the number of categories when known, else round(√(n / 2)) (the rule of
  /// thumb of Mardia, Kent & Bibby 1979, §13.4), clamped to [1, n].
  std::size_t k = 0;
  std::size_t cluster_count = 0;  ///< 0 = the silhouette cut, else exactly this many shape clusters
  std::size_t max_clusters = 20;  ///< largest count the silhouette cut tries
  PartSets part_sets = PartSets::Auto;
  PartGraphOptions part_graph{};
  MarkovClusteringOptions mcl{};
  bool similarity_links = true;  ///< weigh a pair's part links by pair_similarity (false: all 1)
  double edge_quantile = 0.5;    ///< exploration map: Delaunay edges kept up to this quantile of their distances
  double max_edge_distance = std::numeric_limits<double>::infinity();
  TransitiveOptions transitive{};
  std::size_t bridges = 16;     ///< nearest shapes per shape in the bridge graph (BridgeGraphOptions)
  std::size_t retrieval_k = 5;  ///< P@k of the ranking scores (categories known)
  bool quiet = false;           ///< no progress lines
};

/// What one run did (the analyses themselves are read back from the published file).
struct AnalysisRunSummary {
  std::filesystem::path file;  ///< the published analysis.h5
  std::uintmax_t file_bytes = 0;
  std::vector<std::pair<std::string, double>> seconds;  ///< wall seconds per step, in order
  std::uint64_t pairs_read = 0;                         ///< pair records streamed (each pass counted)
  std::uint64_t part_pairs_read = 0;
  std::string labels_problem;  ///< why part labels were not used (empty when they were)
  bool partial = false;        ///< the store does not hold every pair yet
};

/// Every analysis parameter as canonical "key=value" lines (storage/run_parameters.h), for `k` the
/// effective k-medoids count and `analyses` the analyses run.
[[nodiscard]] std::string describe_analysis_parameters(const AnalysisRunOptions& options, std::size_t k,
                                                       const std::vector<std::string>& analyses);

/// Runs the analyses of `options` on the store and publishes them into RESULTS/analysis/.
/// Memory: the store reader's matrix plus three n × n matrices (directed energies, uncovered shares,
/// the distance), the bridge graph and chosen transitive pairs, and the part graphs of the sets
/// (bounded per part); correspondences are streamed one store row at a time, twice.
/// \throw MissingInput when RESULTS holds no store or no computed pair (naming `topomorph allpairs`);
///        InvalidInput for bad options; StoreError / IoError from the store
[[nodiscard]] AnalysisRunSummary run_analysis(const AnalysisRunOptions& options);

}  // namespace topomorph::engine
