// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the analysis run of a store — writer and reader of analysis.h5.
#include "storage/analysis_store.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>

#include "core/common/errors.h"
#include "storage/batch_log.h"
#include "storage/durable_file.h"
#include "storage/hdf5_file.h"
#include "storage/hdf5_library.h"
#include "storage/run_journal.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
using detail::H5Dataset;
using detail::H5File;
using detail::H5Id;
using detail::RowWriter;

namespace {

// ---- compound types of the analysis rows (memory layout == file layout, packed) ----------------
#define TOPOMORPH_FIELD(T, field, type) H5Tinsert(t.get(), #field, offsetof(T, field), type)

H5Id retrieval_row_type() {
  using T = schema::RetrievalRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose);
  const H5Id name = detail::fixed_string_type(schema::kDistanceNameLength);
  TOPOMORPH_FIELD(T, distance, name.get());
  TOPOMORPH_FIELD(T, category, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, queries, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, nearest_accuracy, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, precision_at_k, H5T_NATIVE_DOUBLE);
  return t;
}

H5Id medoid_row_type() {
  using T = schema::MedoidRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose);
  TOPOMORPH_FIELD(T, set, H5T_NATIVE_UINT8);
  TOPOMORPH_FIELD(T, group, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, shape, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, members, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, missing, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, distance_sum, H5T_NATIVE_DOUBLE);
  return t;
}

H5Id dendrogram_row_type() {
  using T = schema::DendrogramRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose);
  TOPOMORPH_FIELD(T, a, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, b, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, height, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, size, H5T_NATIVE_UINT32);
  return t;
}

H5Id silhouette_row_type() {
  using T = schema::SilhouetteRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose);
  TOPOMORPH_FIELD(T, count, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, silhouette, H5T_NATIVE_DOUBLE);
  return t;
}

H5Id part_set_row_type() {
  using T = schema::PartSetRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose);
  TOPOMORPH_FIELD(T, category, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, shapes, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, pairs, H5T_NATIVE_UINT64);
  TOPOMORPH_FIELD(T, part_pairs, H5T_NATIVE_UINT64);
  TOPOMORPH_FIELD(T, links, H5T_NATIVE_UINT64);
  TOPOMORPH_FIELD(T, class_begin, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, classes, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, iterations, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, converged, H5T_NATIVE_UINT8);
  return t;
}

H5Id part_score_row_type() {
  using T = schema::PartScoreRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose);
  TOPOMORPH_FIELD(T, category, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, pairs, H5T_NATIVE_UINT64);
  TOPOMORPH_FIELD(T, precision, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, recall, H5T_NATIVE_DOUBLE);
  return t;
}

H5Id map_edge_row_type() {
  using T = schema::MapEdgeRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose);
  TOPOMORPH_FIELD(T, a, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, b, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, distance, H5T_NATIVE_DOUBLE);
  return t;
}

H5Id transitive_row_type() {
  using T = schema::TransitiveRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose);
  TOPOMORPH_FIELD(T, source, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, target, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, hops, H5T_NATIVE_UINT8);
  TOPOMORPH_FIELD(T, direct_distance, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, cost, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, path_begin, H5T_NATIVE_UINT64);
  TOPOMORPH_FIELD(T, part_pair_begin, H5T_NATIVE_UINT64);
  TOPOMORPH_FIELD(T, part_pair_count, H5T_NATIVE_UINT32);
  return t;
}

H5Id composed_pair_row_type() {
  using T = schema::ComposedPairRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose);
  TOPOMORPH_FIELD(T, source_part, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, target_part, H5T_NATIVE_UINT32);
  return t;
}

H5Id transitive_score_row_type() {
  using T = schema::TransitiveScoreRow;
  H5Id t(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose);
  TOPOMORPH_FIELD(T, category, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, pairs, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, chosen, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, better, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, worse, H5T_NATIVE_UINT32);
  TOPOMORPH_FIELD(T, chosen_direct_precision, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, chosen_direct_recall, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, chosen_transitive_precision, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, chosen_transitive_recall, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, all_direct_precision, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, all_direct_recall, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, all_chosen_precision, H5T_NATIVE_DOUBLE);
  TOPOMORPH_FIELD(T, all_chosen_recall, H5T_NATIVE_DOUBLE);
  return t;
}

#undef TOPOMORPH_FIELD

template <typename Row>
void write_table(H5File& f, const std::string& name, const H5Id& type, const std::vector<Row>& rows) {
  f.write_array(name, type.get(), rows.data(), rows.size(), sizeof(Row));
}

void write_u32(H5File& f, const std::string& name, const std::vector<std::uint32_t>& values) {
  f.write_array(name, H5T_NATIVE_UINT32, values.data(), values.size(), sizeof(std::uint32_t));
}

void write_u64(H5File& f, const std::string& name, const std::vector<std::uint64_t>& values) {
  f.write_array(name, H5T_NATIVE_UINT64, values.data(), values.size(), sizeof(std::uint64_t));
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& s : names) out += (out.empty() ? "" : ",") + s;
  return out;
}

fs::path analysis_dir(const fs::path& results_dir) { return results_dir / schema::kAnalysisDir; }

}  // namespace

// ================================================================================================
// Writer
// ================================================================================================

struct AnalysisWriter::Impl {
  fs::path results_dir;
  fs::path dir;
  fs::path tmp;
  AnalysisManifest manifest;
  std::string manifest_text;
  std::optional<H5File> file;
  bool wrote_shapes = false, wrote_distance = false, published = false;
  // The transitive tables while they are being written.
  bool transitive_open = false, transitive_done = false;
  std::optional<RowWriter> pairs, paths, part_pairs;
  H5Id pair_type, composed_type;
  std::vector<std::uint64_t> row_offsets;
  std::uint64_t rows = 0, path_at = 0, part_pair_at = 0, rows_planned = 0, paths_planned = 0, part_pairs_planned = 0;
  std::uint32_t last_source = 0, last_target = 0;

  ~Impl() {
    if (published) return;
    // Nothing of an unfinished run may stay behind: the writers close first, then the file.
    pairs.reset();
    paths.reset();
    part_pairs.reset();
    file.reset();
    std::error_code ec;
    fs::remove(tmp, ec);
  }
  H5File& h5() {
    if (!file) throw StoreError(tmp.string() + ": the analysis file is closed");
    return *file;
  }
};

AnalysisWriter::AnalysisWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AnalysisWriter::AnalysisWriter(AnalysisWriter&&) noexcept = default;
AnalysisWriter& AnalysisWriter::operator=(AnalysisWriter&&) noexcept = default;
AnalysisWriter::~AnalysisWriter() = default;

AnalysisWriter AnalysisWriter::create(const fs::path& results_dir, const AnalysisManifest& manifest) {
  std::error_code ec;
  if (!fs::exists(results_dir / schema::kManifestFile, ec))
    throw StoreError(results_dir.string() + ": not a topomorph result store (no manifest.json)");
  auto impl = std::make_unique<Impl>();
  impl->results_dir = results_dir;
  impl->dir = analysis_dir(results_dir);
  fs::create_directories(impl->dir, ec);
  if (ec) throw CannotCreate(impl->dir.string() + ": cannot create (" + ec.message() + ")");
  impl->tmp = temporary_path(impl->dir / schema::kAnalysisFile);
  impl->manifest = manifest;
  impl->manifest_text = format_analysis_manifest(manifest);
  impl->file.emplace(H5File::create(impl->tmp));
  H5File& f = *impl->file;
  f.attr_string("/", schema::kAttrFormat, schema::kAnalysisFormatName);
  f.attr_u64("/", schema::kAttrVersion, schema::kAnalysisVersion);
  f.attr_string("/", schema::kAttrFingerprint, manifest.collection_fingerprint);
  f.attr_string("/", schema::kAttrAllPairsRun, manifest.allpairs_run_fingerprint);
  f.attr_string("/", schema::kAttrMethod, manifest.method);
  f.attr_u64("/", schema::kAttrSeed, manifest.seed);
  f.attr_u64("/", schema::kAttrShapeCount, manifest.shape_count);
  f.attr_u64("/", schema::kAttrPairCount, manifest.pair_total);
  f.attr_u64("/", schema::kAttrSourcePairs, manifest.source_pairs);
  f.attr_string("/", schema::kAttrSourceResultsHash, manifest.source_results_hash);
  f.attr_string("/", schema::kAttrDistanceName, manifest.distance);
  f.attr_string("/", schema::kAttrAnalyses, joined(manifest.analyses));
  f.attr_string("/", schema::kAttrCategorySource, manifest.category_source);
  f.attr_u64("/", schema::kAttrHasPartLabels, manifest.has_part_labels ? 1 : 0);
  f.attr_string("/", schema::kAttrManifestJson, impl->manifest_text);
  f.attr_string("/", schema::kAttrToolVersion, manifest.tool_version);
  f.attr_string("/", schema::kAttrHdf5Version, hdf5_version());
  return AnalysisWriter(std::move(impl));
}

void AnalysisWriter::write_shapes(const AnalysisShapes& shapes) {
  Impl& s = *impl_;
  TOPOMORPH_CHECK(shapes.names.size() == s.manifest.shape_count && shapes.category.size() == s.manifest.shape_count,
                  fmt::format("analysis shapes: {} names and {} categories for {} shapes", shapes.names.size(),
                              shapes.category.size(), s.manifest.shape_count));
  for (std::uint32_t c : shapes.category)
    TOPOMORPH_CHECK(c == schema::kNoCategory || c < shapes.category_names.size(), "analysis shapes: category out of range");
  H5File& f = s.h5();
  f.create_group(schema::kAnShapesGroup);
  f.write_strings(schema::kAnShapeNames, shapes.names);
  write_u32(f, schema::kAnShapeCategory, shapes.category);
  f.create_group(schema::kAnCategoriesGroup);
  f.write_strings(schema::kAnCategoryNames, shapes.category_names);
  s.wrote_shapes = true;
}

void AnalysisWriter::write_distance(const std::vector<double>& matrix, const std::vector<double>& uncovered,
                                    double uncovered_weight, const std::string& coverage) {
  Impl& s = *impl_;
  const std::size_t n = s.manifest.shape_count;
  TOPOMORPH_CHECK(
      matrix.size() == n * n && uncovered.size() == n * n,
      fmt::format("analysis distance: matrices of {} and {} values for {} shapes", matrix.size(), uncovered.size(), n));
  H5File& f = s.h5();
  f.create_group(schema::kAnDistanceGroup);
  f.attr_string(schema::kAnDistanceGroup, schema::kAttrDistanceName, s.manifest.distance);
  f.attr_f64(schema::kAnDistanceGroup, schema::kAttrUncoveredWeight, uncovered_weight);
  f.attr_string(schema::kAnDistanceGroup, schema::kAttrCoverage, coverage);
  f.write_matrix(schema::kAnDistanceMatrix, matrix.data(), n, n);
  f.write_matrix(schema::kAnUncoveredShare, uncovered.data(), n, n);
  s.wrote_distance = true;
}

void AnalysisWriter::write_retrieval(std::size_t k, const std::vector<schema::RetrievalRow>& rows) {
  H5File& f = impl_->h5();
  f.create_group(schema::kAnRetrievalGroup);
  f.attr_u64(schema::kAnRetrievalGroup, "k", k);
  write_table(f, schema::kAnRetrievalScores, retrieval_row_type(), rows);
}

void AnalysisWriter::write_medoids(const std::vector<schema::MedoidRow>& sets, const KMedoidsRecord& k) {
  H5File& f = impl_->h5();
  const std::string g = schema::kAnMedoidsGroup;
  f.create_group(g);
  f.attr_string(g, "method", "medoid: least distance sum; k-medoids: PAM BUILD + FastPAM1 SWAP (Schubert & Rousseeuw 2019)");
  f.attr_u64(g, "k", k.medoids.size());
  f.attr_f64(g, "cost", k.cost);
  f.attr_f64(g, "build_cost", k.build_cost);
  f.attr_u64(g, "swaps", k.swaps);
  f.attr_u64(g, "converged", k.converged ? 1 : 0);
  write_table(f, schema::kAnMedoidSets, medoid_row_type(), sets);
  write_u32(f, schema::kAnKMedoids, k.medoids);
  write_u32(f, schema::kAnKAssignment, k.assignment);
}

void AnalysisWriter::write_clusters(const ShapeClusterRecord& c) {
  H5File& f = impl_->h5();
  const std::string g = schema::kAnClustersGroup;
  f.create_group(g);
  f.attr_string(g, "method", "average linkage (UPGMA) by the nearest-neighbour chain (Muellner 2011)");
  f.attr_string(g, "cut", c.cut);
  f.attr_u64(g, "count", c.count);
  f.attr_f64(g, "silhouette", c.silhouette);
  write_u32(f, schema::kAnClusterOfShape, c.cluster);
  write_table(f, schema::kAnDendrogram, dendrogram_row_type(), c.dendrogram);
  write_table(f, schema::kAnSilhouettes, silhouette_row_type(), c.silhouettes);
}

void AnalysisWriter::write_parts(const PartClassRecord& p) {
  H5File& f = impl_->h5();
  const std::string g = schema::kAnPartsGroup;
  f.create_group(g);
  f.attr_string(g, "method", "Markov clustering (MCL, van Dongen 2000) of the part graph of each set");
  write_u64(f, schema::kAnPartShapeOffsets, p.shape_offsets);
  write_u32(f, schema::kAnPartClass, p.part_class);
  write_table(f, schema::kAnPartSets, part_set_row_type(), p.sets);
  write_table(f, schema::kAnPartScores, part_score_row_type(), p.scores);
}

void AnalysisWriter::write_embedding(const EmbeddingRecord& e) {
  Impl& s = *impl_;
  TOPOMORPH_CHECK(e.points.size() == 2 * s.manifest.shape_count, "analysis embedding: points are not n × 2");
  H5File& f = s.h5();
  const std::string g = schema::kAnEmbeddingGroup;
  f.create_group(g);
  f.attr_string(g, "method", "classical MDS (Torgerson 1952) by block Krylov iteration; Delaunay edges (CGAL)");
  f.attr_f64(g, "stress", e.stress);
  f.attr_f64(g, "eigenvalue_1", e.eigenvalue_1);
  f.attr_f64(g, "eigenvalue_2", e.eigenvalue_2);
  f.attr_f64(g, "edge_threshold", e.edge_threshold);
  f.attr_f64(g, "edge_quantile", e.edge_quantile);
  f.attr_u64(g, "delaunay_edges", e.delaunay_edges);
  f.attr_u64(g, "products", e.products);
  f.attr_u64(g, "converged", e.converged ? 1 : 0);
  f.write_matrix(schema::kAnEmbeddingPoints, e.points.data(), s.manifest.shape_count, 2);
  write_table(f, schema::kAnEmbeddingEdges, map_edge_row_type(), e.edges);
  write_u32(f, schema::kAnEmbeddingRepresentative, e.representative);
}

void AnalysisWriter::begin_transitive(const TransitiveSummary& t, std::uint64_t path_shapes, std::uint64_t part_pairs) {
  Impl& s = *impl_;
  TOPOMORPH_CHECK(!s.transitive_open && !s.transitive_done, "analysis transitive: tables already begun");
  H5File& f = s.h5();
  const std::string g = schema::kAnTransitiveGroup;
  f.create_group(g);
  f.attr_string(g, "method",
                "cheapest bridge path of 2..max_hops hops over each shape's nearest (hop-limited Bellman-Ford), part "
                "correspondences composed along it, chosen when its summed distance < path_ratio x direct (thesis 3.6.1)");
  f.attr_u64(g, "pairs_considered", t.pairs_considered);
  f.attr_u64(g, "pairs_with_bridge", t.pairs_with_bridge);
  f.attr_u64(g, "pairs_chosen", t.pairs_chosen);
  f.attr_u64(g, "max_hops", t.max_hops);
  f.attr_u64(g, "bridges", t.bridges);
  f.attr_f64(g, "path_ratio", t.path_ratio);
  f.attr_f64(g, "poor_distance", t.poor_distance);
  s.pair_type = transitive_row_type();
  s.composed_type = composed_pair_row_type();
  s.pairs.emplace(f, schema::kAnTransitivePairs, s.pair_type.get(), t.pairs_chosen, sizeof(schema::TransitiveRow));
  s.paths.emplace(f, schema::kAnTransitivePaths, H5T_NATIVE_UINT32, path_shapes, sizeof(std::uint32_t));
  s.part_pairs.emplace(f, schema::kAnTransitivePartPairs, s.composed_type.get(), part_pairs, sizeof(schema::ComposedPairRow));
  s.row_offsets.assign(s.manifest.shape_count + 1, 0);
  s.rows_planned = t.pairs_chosen;
  s.paths_planned = path_shapes;
  s.part_pairs_planned = part_pairs;
  s.transitive_open = true;
}

void AnalysisWriter::add_transitive(std::uint32_t source, std::uint32_t target, double direct_distance, double cost,
                                    std::span<const std::size_t> path, std::span<const PartPair> part_pairs) {
  Impl& s = *impl_;
  TOPOMORPH_CHECK(s.transitive_open, "analysis transitive: add before begin");
  const std::uint32_t n = s.manifest.shape_count;
  TOPOMORPH_CHECK(source < target && target < n, fmt::format("analysis transitive: pair ({}, {}) out of range", source, target));
  TOPOMORPH_CHECK(s.rows == 0 || source > s.last_source || (source == s.last_source && target > s.last_target),
                  fmt::format("analysis transitive: pair ({}, {}) out of (source, target) order", source, target));
  TOPOMORPH_CHECK(
      path.size() >= 3 && path.size() <= 256 && path.front() == source && path.back() == target,
      fmt::format("analysis transitive: the path of pair ({}, {}) does not run from source to target", source, target));
  schema::TransitiveRow row;
  row.source = source;
  row.target = target;
  row.hops = static_cast<std::uint8_t>(path.size() - 1);
  row.direct_distance = direct_distance;
  row.cost = cost;
  row.path_begin = s.path_at;
  row.part_pair_begin = s.part_pair_at;
  row.part_pair_count = static_cast<std::uint32_t>(part_pairs.size());
  s.pairs->push(&row);
  for (std::size_t shape : path) {
    const auto v = static_cast<std::uint32_t>(shape);
    s.paths->push(&v);
  }
  for (const auto& [a, b] : part_pairs) {
    const schema::ComposedPairRow r{a.value, b.value};
    s.part_pairs->push(&r);
  }
  s.path_at += path.size();
  s.part_pair_at += part_pairs.size();
  ++s.row_offsets[source + 1];
  ++s.rows;
  s.last_source = source;
  s.last_target = target;
}

void AnalysisWriter::end_transitive(const std::vector<schema::TransitiveScoreRow>& scores) {
  Impl& s = *impl_;
  TOPOMORPH_CHECK(s.transitive_open, "analysis transitive: end before begin");
  if (s.rows != s.rows_planned || s.path_at != s.paths_planned || s.part_pair_at != s.part_pairs_planned)
    throw StoreError(fmt::format("analysis transitive: {} rows, {} path shapes, {} part pairs written of {}, {}, {} planned",
                                 s.rows, s.path_at, s.part_pair_at, s.rows_planned, s.paths_planned, s.part_pairs_planned));
  s.pairs->finish();
  s.paths->finish();
  s.part_pairs->finish();
  s.pairs.reset();
  s.paths.reset();
  s.part_pairs.reset();
  for (std::size_t i = 1; i < s.row_offsets.size(); ++i) s.row_offsets[i] += s.row_offsets[i - 1];
  H5File& f = s.h5();
  write_u64(f, schema::kAnTransitiveRowOffsets, s.row_offsets);
  write_table(f, schema::kAnTransitiveScores, transitive_score_row_type(), scores);
  s.transitive_open = false;
  s.transitive_done = true;
}

void AnalysisWriter::publish() {
  Impl& s = *impl_;
  TOPOMORPH_CHECK(s.wrote_shapes && s.wrote_distance, "analysis: shapes and distance must be written before publish");
  TOPOMORPH_CHECK(!s.transitive_open, "analysis: transitive tables begun but not ended");
  TOPOMORPH_CHECK(s.manifest.has(schema::kAnalysisTransitive) == s.transitive_done,
                  "analysis: the manifest's transitive entry disagrees with the tables written");
  try {
    s.h5().close();
  } catch (const Error& e) {
    throw IoError(std::string("cannot write the analysis: ") + e.what());
  }
  s.file.reset();
  // The file first, then its copy of the manifest: a reader trusts the published file's own copy,
  // so a stop between the two leaves a consistent analysis and a stale manifest.json that the
  // next run (or `store check`) sees.
  const BatchLog log = BatchLog::open(s.dir, {schema::kRunAnalysis, s.manifest.allpairs_run_fingerprint, 0}, 0);
  log.publish(s.tmp, schema::kAnalysisFile);
  s.published = true;
  write_file_atomically(s.dir / schema::kManifestFile, s.manifest_text);
}

// ================================================================================================
// Reader
// ================================================================================================

struct AnalysisReader::Impl {
  fs::path results_dir;
  std::optional<H5File> file;
  AnalysisManifest manifest;
  AnalysisShapes shapes;
  double uncovered_weight = 0;
  std::size_t retrieval_k = 0;
  std::vector<schema::RetrievalRow> retrieval;
  std::vector<schema::MedoidRow> medoids;
  KMedoidsRecord k_medoids;
  ShapeClusterRecord clusters;
  PartClassRecord parts;
  EmbeddingRecord embedding;
  TransitiveSummary transitive;
  std::vector<schema::TransitiveScoreRow> transitive_scores;
  std::vector<std::uint64_t> transitive_offsets;
  H5Dataset matrix, uncovered, transitive_pairs, transitive_paths, transitive_part_pairs;
  mutable std::mutex h5;  ///< serialises reads of the open datasets

  void check_id(std::uint32_t i) const {
    if (i >= manifest.shape_count)
      throw NotFound(fmt::format("{}: no shape {} (the analysis has {} shapes)", results_dir.string(), i, manifest.shape_count));
  }
  std::vector<double> matrix_row(const H5Dataset& ds, std::uint32_t i) const {
    check_id(i);
    std::vector<double> row(manifest.shape_count);
    std::lock_guard lock(h5);
    ds.read_matrix_rows(row.data(), i, 1);
    return row;
  }
};

AnalysisReader::AnalysisReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AnalysisReader::~AnalysisReader() = default;

std::unique_ptr<AnalysisReader> AnalysisReader::open(const fs::path& results_dir) {
  const fs::path dir = analysis_dir(results_dir);
  const fs::path path = dir / schema::kAnalysisFile;
  std::error_code ec;
  if (!fs::exists(results_dir / schema::kManifestFile, ec))
    throw MissingInput(results_dir.string() + ": not a topomorph result store (no manifest.json)");
  if (!fs::exists(path, ec))
    throw MissingInput(
        fmt::format("{}: no analysis yet; run `topomorph analyze {}`", results_dir.string(), results_dir.string()));
  // The hash before HDF5 parses anything (the library is not hardened against damaged files).
  const Journal journal = read_journal(dir / schema::kJournalFile);
  const JournalEntry* sealed = last_publish(journal, schema::kAnalysisFile);
  if (sealed == nullptr)
    throw StoreError(path.string() + ": has no publish line in its journal (a run stopped while publishing it); rerun " +
                     "`topomorph analyze`");
  if (fs::file_size(path, ec) != sealed->count || file_hash(path) != sealed->hash)
    throw StoreError(path.string() + ": differs from its journaled hash (damaged or replaced); rerun `topomorph analyze`");

  auto impl = std::make_unique<Impl>();
  Impl& s = *impl;
  s.results_dir = results_dir;
  s.file.emplace(H5File::open_read(path));
  const H5File& f = *s.file;
  if (f.read_attr_string("/", schema::kAttrFormat) != schema::kAnalysisFormatName)
    throw StoreError(path.string() + ": not a topomorph analysis file");
  if (f.read_attr_u64("/", schema::kAttrVersion) != static_cast<std::uint64_t>(schema::kAnalysisVersion))
    throw StoreError(fmt::format("{}: analysis of schema version {}, this topomorph reads version {} (rerun `topomorph analyze`)",
                                 path.string(), f.read_attr_u64("/", schema::kAttrVersion), schema::kAnalysisVersion));
  s.manifest = parse_analysis_manifest(f.read_attr_string("/", schema::kAttrManifestJson), path.string());
  const std::size_t n = s.manifest.shape_count;

  s.shapes.names = f.read_strings(schema::kAnShapeNames);
  s.shapes.category = f.read_vector<std::uint32_t>(schema::kAnShapeCategory, H5T_NATIVE_UINT32);
  s.shapes.category_names = f.read_strings(schema::kAnCategoryNames);
  if (s.shapes.names.size() != n || s.shapes.category.size() != n)
    throw StoreError(path.string() + ": /shapes does not hold one entry per shape");
  s.uncovered_weight = f.read_attr_f64(schema::kAnDistanceGroup, schema::kAttrUncoveredWeight);
  s.matrix = f.open_dataset(schema::kAnDistanceMatrix);
  s.uncovered = f.open_dataset(schema::kAnUncoveredShare);
  if (s.matrix.dims() != std::vector<hsize_t>{n, n} || s.uncovered.dims() != std::vector<hsize_t>{n, n})
    throw StoreError(path.string() + ": /distance matrices are not n × n");
  if (f.exists(schema::kAnRetrievalScores)) {
    s.retrieval_k = f.read_attr_u64(schema::kAnRetrievalGroup, "k");
    s.retrieval = f.read_vector<schema::RetrievalRow>(schema::kAnRetrievalScores, retrieval_row_type().get());
  }
  if (s.manifest.has(schema::kAnalysisMedoids)) {
    s.medoids = f.read_vector<schema::MedoidRow>(schema::kAnMedoidSets, medoid_row_type().get());
    s.k_medoids.medoids = f.read_vector<std::uint32_t>(schema::kAnKMedoids, H5T_NATIVE_UINT32);
    s.k_medoids.assignment = f.read_vector<std::uint32_t>(schema::kAnKAssignment, H5T_NATIVE_UINT32);
    s.k_medoids.cost = f.read_attr_f64(schema::kAnMedoidsGroup, "cost");
    s.k_medoids.build_cost = f.read_attr_f64(schema::kAnMedoidsGroup, "build_cost");
    s.k_medoids.swaps = f.read_attr_u64(schema::kAnMedoidsGroup, "swaps");
    s.k_medoids.converged = f.read_attr_u64(schema::kAnMedoidsGroup, "converged") != 0;
  }
  if (s.manifest.has(schema::kAnalysisClusters)) {
    s.clusters.cluster = f.read_vector<std::uint32_t>(schema::kAnClusterOfShape, H5T_NATIVE_UINT32);
    s.clusters.count = static_cast<std::uint32_t>(f.read_attr_u64(schema::kAnClustersGroup, "count"));
    s.clusters.silhouette = f.read_attr_f64(schema::kAnClustersGroup, "silhouette");
    s.clusters.cut = f.read_attr_string(schema::kAnClustersGroup, "cut");
    s.clusters.dendrogram = f.read_vector<schema::DendrogramRow>(schema::kAnDendrogram, dendrogram_row_type().get());
    s.clusters.silhouettes = f.read_vector<schema::SilhouetteRow>(schema::kAnSilhouettes, silhouette_row_type().get());
  }
  if (s.manifest.has(schema::kAnalysisParts)) {
    s.parts.shape_offsets = f.read_vector<std::uint64_t>(schema::kAnPartShapeOffsets, H5T_NATIVE_UINT64);
    s.parts.part_class = f.read_vector<std::uint32_t>(schema::kAnPartClass, H5T_NATIVE_UINT32);
    s.parts.sets = f.read_vector<schema::PartSetRow>(schema::kAnPartSets, part_set_row_type().get());
    s.parts.scores = f.read_vector<schema::PartScoreRow>(schema::kAnPartScores, part_score_row_type().get());
  }
  if (s.manifest.has(schema::kAnalysisEmbedding)) {
    const std::string g = schema::kAnEmbeddingGroup;
    s.embedding.points = f.read_vector<double>(schema::kAnEmbeddingPoints, H5T_NATIVE_DOUBLE);
    s.embedding.edges = f.read_vector<schema::MapEdgeRow>(schema::kAnEmbeddingEdges, map_edge_row_type().get());
    s.embedding.representative = f.read_vector<std::uint32_t>(schema::kAnEmbeddingRepresentative, H5T_NATIVE_UINT32);
    s.embedding.stress = f.read_attr_f64(g, "stress");
    s.embedding.eigenvalue_1 = f.read_attr_f64(g, "eigenvalue_1");
    s.embedding.eigenvalue_2 = f.read_attr_f64(g, "eigenvalue_2");
    s.embedding.edge_threshold = f.read_attr_f64(g, "edge_threshold");
    s.embedding.edge_quantile = f.read_attr_f64(g, "edge_quantile");
    s.embedding.delaunay_edges = f.read_attr_u64(g, "delaunay_edges");
    s.embedding.products = f.read_attr_u64(g, "products");
    s.embedding.converged = f.read_attr_u64(g, "converged") != 0;
  }
  if (s.manifest.has(schema::kAnalysisTransitive)) {
    const std::string g = schema::kAnTransitiveGroup;
    s.transitive.pairs_considered = f.read_attr_u64(g, "pairs_considered");
    s.transitive.pairs_with_bridge = f.read_attr_u64(g, "pairs_with_bridge");
    s.transitive.pairs_chosen = f.read_attr_u64(g, "pairs_chosen");
    s.transitive.max_hops = static_cast<std::uint32_t>(f.read_attr_u64(g, "max_hops"));
    s.transitive.bridges = static_cast<std::uint32_t>(f.read_attr_u64(g, "bridges"));
    s.transitive.path_ratio = f.read_attr_f64(g, "path_ratio");
    s.transitive.poor_distance = f.read_attr_f64(g, "poor_distance");
    s.transitive_scores =
        f.read_vector<schema::TransitiveScoreRow>(schema::kAnTransitiveScores, transitive_score_row_type().get());
    s.transitive_offsets = f.read_vector<std::uint64_t>(schema::kAnTransitiveRowOffsets, H5T_NATIVE_UINT64);
    s.transitive_pairs = f.open_dataset(schema::kAnTransitivePairs);
    s.transitive_paths = f.open_dataset(schema::kAnTransitivePaths);
    s.transitive_part_pairs = f.open_dataset(schema::kAnTransitivePartPairs);
    if (s.transitive_offsets.size() != n + 1 || s.transitive_offsets.back() != s.transitive_pairs.dims().at(0) ||
        s.transitive.pairs_chosen != s.transitive_offsets.back())
      throw StoreError(path.string() + ": /transitive/row_offsets do not cover the pairs");
  }
  return std::unique_ptr<AnalysisReader>(new AnalysisReader(std::move(impl)));
}

const AnalysisManifest& AnalysisReader::manifest() const { return impl_->manifest; }
const AnalysisShapes& AnalysisReader::shapes() const { return impl_->shapes; }
std::uint32_t AnalysisReader::shape_count() const { return impl_->manifest.shape_count; }
std::vector<double> AnalysisReader::distance_row(std::uint32_t i) const { return impl_->matrix_row(impl_->matrix, i); }
std::vector<double> AnalysisReader::uncovered_row(std::uint32_t i) const { return impl_->matrix_row(impl_->uncovered, i); }
double AnalysisReader::uncovered_weight() const { return impl_->uncovered_weight; }
std::size_t AnalysisReader::retrieval_k() const { return impl_->retrieval_k; }
const std::vector<schema::RetrievalRow>& AnalysisReader::retrieval() const { return impl_->retrieval; }
const std::vector<schema::MedoidRow>& AnalysisReader::medoids() const { return impl_->medoids; }
const KMedoidsRecord& AnalysisReader::k_medoids() const { return impl_->k_medoids; }
const ShapeClusterRecord& AnalysisReader::clusters() const { return impl_->clusters; }
const PartClassRecord& AnalysisReader::parts() const { return impl_->parts; }
const EmbeddingRecord& AnalysisReader::embedding() const { return impl_->embedding; }
const TransitiveSummary& AnalysisReader::transitive_summary() const { return impl_->transitive; }
const std::vector<schema::TransitiveScoreRow>& AnalysisReader::transitive_scores() const { return impl_->transitive_scores; }

std::vector<TransitiveRecord> AnalysisReader::transitive_row(std::uint32_t i) const {
  const Impl& s = *impl_;
  s.check_id(i);
  std::vector<TransitiveRecord> out;
  if (s.transitive_offsets.empty()) return out;
  const std::uint64_t first = s.transitive_offsets[i], count = s.transitive_offsets[i + 1] - first;
  if (count == 0) return out;
  const std::string where = (analysis_dir(s.results_dir) / schema::kAnalysisFile).string();
  std::vector<schema::TransitiveRow> rows(count);
  std::lock_guard lock(s.h5);
  s.transitive_pairs.read_rows(transitive_row_type().get(), rows.data(), first, count);
  // A row's paths and part pairs follow each other, as they were written.
  const std::uint64_t path_first = rows.front().path_begin;
  const std::uint64_t path_end = rows.back().path_begin + rows.back().hops + 1u;
  const std::uint64_t pp_first = rows.front().part_pair_begin;
  const std::uint64_t pp_end = rows.back().part_pair_begin + rows.back().part_pair_count;
  if (path_end < path_first || pp_end < pp_first) throw StoreError(where + ": transitive rows out of order");
  std::vector<std::uint32_t> paths(path_end - path_first);
  s.transitive_paths.read_rows(H5T_NATIVE_UINT32, paths.data(), path_first, paths.size());
  std::vector<schema::ComposedPairRow> part_pairs(pp_end - pp_first);
  s.transitive_part_pairs.read_rows(composed_pair_row_type().get(), part_pairs.data(), pp_first, part_pairs.size());
  for (const schema::TransitiveRow& row : rows) {
    if (row.source != i || row.path_begin < path_first || row.path_begin + row.hops + 1u > path_end ||
        row.part_pair_begin < pp_first || row.part_pair_begin + row.part_pair_count > pp_end)
      throw StoreError(fmt::format("{}: transitive row of pair ({}, {}) out of bounds", where, row.source, row.target));
    TransitiveRecord r;
    r.row = row;
    const auto p = paths.begin() + static_cast<std::ptrdiff_t>(row.path_begin - path_first);
    r.path.assign(p, p + row.hops + 1);
    const auto q = part_pairs.begin() + static_cast<std::ptrdiff_t>(row.part_pair_begin - pp_first);
    for (auto it = q; it != q + row.part_pair_count; ++it)
      r.part_pairs.emplace_back(PartId(it->source_part), PartId(it->target_part));
    out.push_back(std::move(r));
  }
  return out;
}

std::optional<TransitiveRecord> AnalysisReader::transitive(std::uint32_t i, std::uint32_t j) const {
  impl_->check_id(j);
  const std::uint32_t a = std::min(i, j), b = std::max(i, j);
  for (TransitiveRecord& r : transitive_row(a)) {
    if (r.row.target != b) continue;
    if (i > j) {
      // Seen from i: the path reversed, the pairs transposed.
      std::reverse(r.path.begin(), r.path.end());
      std::swap(r.row.source, r.row.target);
      for (auto& [p, q] : r.part_pairs) std::swap(p, q);
      std::sort(r.part_pairs.begin(), r.part_pairs.end());
    }
    return r;
  }
  return std::nullopt;
}

}  // namespace topomorph::storage
