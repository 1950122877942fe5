// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the analysis run of a store, RESULTS/analysis/ (layout in result_schema.h, "the
// analysis run"; README "Collection analyses") — its writer and its reader (what `store` commands
// and the query service read). Its identity: analysis_manifest.h; its check: analysis_check.h.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/evaluation/ground_truth.h"
#include "storage/analysis_manifest.h"
#include "storage/result_schema.h"

namespace topomorph::storage {

/// The shapes as the analysis saw them.
struct AnalysisShapes {
  std::vector<std::string> names;           ///< n, as the store's manifest
  std::vector<std::string> category_names;  ///< C, ascending
  std::vector<std::uint32_t> category;      ///< per shape, index into category_names or schema::kNoCategory
};

struct KMedoidsRecord {
  std::vector<std::uint32_t> medoids;     ///< k shape ids, ascending
  std::vector<std::uint32_t> assignment;  ///< per shape, index into medoids
  double cost = 0;                        ///< Σ distance of every shape to its medoid
  double build_cost = 0;                  ///< the same after PAM's BUILD
  std::uint64_t swaps = 0;
  bool converged = false;
};

struct ShapeClusterRecord {
  std::vector<std::uint32_t> cluster;  ///< per shape, 0 .. count − 1
  std::uint32_t count = 0;
  double silhouette = 0;
  std::string cut;  ///< silhouette | count
  std::vector<schema::DendrogramRow> dendrogram;
  std::vector<schema::SilhouetteRow> silhouettes;
};

struct PartClassRecord {
  std::vector<std::uint64_t> shape_offsets;  ///< n + 1
  std::vector<std::uint32_t> part_class;     ///< per (shape, part) node
  std::vector<schema::PartSetRow> sets;
  std::vector<schema::PartScoreRow> scores;
};

struct EmbeddingRecord {
  std::vector<double> points;  ///< n × 2, row-major
  std::vector<schema::MapEdgeRow> edges;
  std::vector<std::uint32_t> representative;
  double stress = 0;
  double eigenvalue_1 = 0, eigenvalue_2 = 0;
  double edge_threshold = 0;  ///< +∞ when every edge was kept
  double edge_quantile = 1;
  std::uint64_t delaunay_edges = 0;
  std::uint64_t products = 0;
  bool converged = false;
};

/// The figures of a transitive analysis (attributes of /transitive).
struct TransitiveSummary {
  std::uint64_t pairs_considered = 0;  ///< unordered pairs the rule was applied to
  std::uint64_t pairs_with_bridge = 0;
  std::uint64_t pairs_chosen = 0;  ///< = rows of /transitive/pairs
  std::uint32_t max_hops = 0;
  std::uint32_t bridges = 0;  ///< nearest shapes kept per shape in the bridge graph
  double path_ratio = 0;
  double poor_distance = 0;
};

/// One stored transitive correspondence.
struct TransitiveRecord {
  schema::TransitiveRow row;
  std::vector<std::uint32_t> path;   ///< hops + 1 shapes, row.source first
  std::vector<PartPair> part_pairs;  ///< (part of row.source, part of row.target), sorted
};

/// Writes one analysis run: analysis.h5 under its temporary name, section by section, then
/// publish(). A writer destroyed before publish() removes its temporary file and changes nothing.
/// Sections left out are absent from the file (the manifest's `analyses` says which are there);
/// shapes and distance are required. Thread-safety: one thread at a time.
class AnalysisWriter {
 public:
  /// \throw StoreError when `results_dir` holds no store; CannotCreate when analysis/ cannot be made
  [[nodiscard]] static AnalysisWriter create(const std::filesystem::path& results_dir, const AnalysisManifest& manifest);
  AnalysisWriter(AnalysisWriter&&) noexcept;
  AnalysisWriter& operator=(AnalysisWriter&&) noexcept;
  ~AnalysisWriter();

  /// \pre names.size() == manifest.shape_count (checked)
  void write_shapes(const AnalysisShapes& shapes);
  /// The n × n collection distance matrix and the n × n uncovered shares (row-major; NaN = missing).
  void write_distance(const std::vector<double>& matrix, const std::vector<double>& uncovered, double uncovered_weight,
                      const std::string& coverage);
  void write_retrieval(std::size_t k, const std::vector<schema::RetrievalRow>& rows);
  void write_medoids(const std::vector<schema::MedoidRow>& sets, const KMedoidsRecord& k_medoids);
  void write_clusters(const ShapeClusterRecord& clusters);
  void write_parts(const PartClassRecord& parts);
  void write_embedding(const EmbeddingRecord& embedding);
  /// Opens the transitive tables for `summary.pairs_chosen` rows holding `path_shapes` path entries
  /// and `part_pairs` composed pairs in all; then add_transitive() per row in (source, target) order,
  /// then end_transitive(). The sizes must come out exact (checked: StoreError).
  void begin_transitive(const TransitiveSummary& summary, std::uint64_t path_shapes, std::uint64_t part_pairs);
  void add_transitive(std::uint32_t source, std::uint32_t target, double direct_distance, double cost,
                      std::span<const std::size_t> path, std::span<const PartPair> part_pairs);
  void end_transitive(const std::vector<schema::TransitiveScoreRow>& scores);

  /// Closes analysis.h5, publishes it through the analysis folder's BatchLog (rename over the old
  /// file, journaled hash), then rewrites manifest.json. \throw IoError; the old analysis stays on failure
  void publish();

 private:
  struct Impl;
  explicit AnalysisWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The analysis of a store, opened once (what the query service serves). Small sections are read at
/// open; the matrices and the transitive tables are read on demand. Sections of analyses not run
/// are empty. Thread-safety: every const member may be called from many threads at once.
class AnalysisReader {
 public:
  /// Opens RESULTS/analysis/analysis.h5 after checking its bytes against the journal's last publish
  /// line. \throw MissingInput when the store has no analysis (naming `topomorph analyze`);
  /// StoreError when it is damaged, unpublished, or of another format or version
  [[nodiscard]] static std::unique_ptr<AnalysisReader> open(const std::filesystem::path& results_dir);
  ~AnalysisReader();
  AnalysisReader(const AnalysisReader&) = delete;
  AnalysisReader& operator=(const AnalysisReader&) = delete;

  [[nodiscard]] const AnalysisManifest& manifest() const;
  [[nodiscard]] const AnalysisShapes& shapes() const;
  [[nodiscard]] std::uint32_t shape_count() const;
  /// Row i of /distance/matrix (n values). \throw NotFound for i ≥ n
  [[nodiscard]] std::vector<double> distance_row(std::uint32_t i) const;
  /// Row i of /distance/uncovered_share. \throw NotFound for i ≥ n
  [[nodiscard]] std::vector<double> uncovered_row(std::uint32_t i) const;
  [[nodiscard]] double uncovered_weight() const;
  [[nodiscard]] std::size_t retrieval_k() const;
  [[nodiscard]] const std::vector<schema::RetrievalRow>& retrieval() const;
  [[nodiscard]] const std::vector<schema::MedoidRow>& medoids() const;
  [[nodiscard]] const KMedoidsRecord& k_medoids() const;
  [[nodiscard]] const ShapeClusterRecord& clusters() const;
  [[nodiscard]] const PartClassRecord& parts() const;
  [[nodiscard]] const EmbeddingRecord& embedding() const;
  [[nodiscard]] const TransitiveSummary& transitive_summary() const;
  [[nodiscard]] const std::vector<schema::TransitiveScoreRow>& transitive_scores() const;
  /// The transitive correspondences chosen for pairs (i, j), j > i, ascending j. \throw NotFound for i ≥ n
  [[nodiscard]] std::vector<TransitiveRecord> transitive_row(std::uint32_t i) const;
  /// The transitive correspondence chosen for the pair (either order: for i > j the path runs from i
  /// and the part pairs are (part of i, part of j)); nullopt when the rule kept the direct one.
  [[nodiscard]] std::optional<TransitiveRecord> transitive(std::uint32_t i, std::uint32_t j) const;

 private:
  struct Impl;
  explicit AnalysisReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace topomorph::storage
