// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one analysis run over a result store.
#include "engine/cli/analysis_run.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "core/collection/bridges_from.h"
#include "core/collection/distance_matrix.h"
#include "core/collection/exploration_map.h"
#include "core/collection/k_medoids.h"
#include "core/collection/medoids.h"
#include "core/collection/pair_similarity.h"
#include "core/collection/part_class_scores.h"
#include "core/collection/retrieval_scores.h"
#include "core/common/errors.h"
#include "core/common/pair_index.h"
#include "core/evaluation/precision_recall.h"
#include "engine/cli/store_distances.h"
#include "storage/analysis_store.h"
#include "storage/file_util.h"
#include "storage/result_schema.h"
#include "storage/run_journal.h"
#include "storage/store_labels.h"
#include "storage/store_reader.h"

namespace topomorph::engine {
namespace fs = std::filesystem;
namespace schema = storage::schema;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* to_string(PartSets s) {
  switch (s) {
    case PartSets::Auto:
      return "auto";
    case PartSets::Category:
      return "category";
    case PartSets::All:
      return "all";
  }
  return "auto";
}

/// The analyses to run, sorted; medoids bring the clusters they are computed per.
std::vector<std::string> selected_analyses(const std::vector<std::string>& asked) {
  const std::vector<std::string> all{schema::kAnalysisClusters, schema::kAnalysisEmbedding, schema::kAnalysisMedoids,
                                     schema::kAnalysisParts, schema::kAnalysisTransitive};
  std::set<std::string> out;
  for (const std::string& a : asked) {
    if (std::find(all.begin(), all.end(), a) == all.end()) throw InvalidInput("unknown analysis '" + a + "'");
    out.insert(a);
  }
  if (out.empty()) out.insert(all.begin(), all.end());
  if (out.contains(schema::kAnalysisMedoids)) out.insert(schema::kAnalysisClusters);
  return {out.begin(), out.end()};
}

bool has(const std::vector<std::string>& analyses, const char* name) {
  return std::find(analyses.begin(), analyses.end(), name) != analyses.end();
}

/// Wall time of each step, logged as it ends.
class Steps {
 public:
  explicit Steps(bool quiet) : quiet_(quiet) {}
  void done(const std::string& name, const std::string& what = {}) {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    seconds.emplace_back(name, s);
    if (!quiet_) spdlog::info("analyze: {} ({:.2f} s){}", name, s, what.empty() ? "" : ": " + what);
  }
  std::vector<std::pair<std::string, double>> seconds;

 private:
  bool quiet_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

/// A collection distance of every pair from the stored inputs: energies of the reader, directed
/// energies and uncovered shares of the pass over the correspondences.
DistanceMatrix distance_matrix(const storage::StoreReader& reader, const std::vector<double>& directed,
                               const std::vector<double>& uncovered, const CollectionDistanceOptions& options) {
  const std::size_t n = reader.shape_count();
  DistanceMatrix d(n);
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) {
      if (std::isnan(directed[i * n + j])) continue;
      const PairDistanceInputs in{reader.distance(i, j), directed[i * n + j], directed[j * n + i], uncovered[i * n + j],
                                  uncovered[j * n + i]};
      d.set_symmetric(i, j, collection_distance(in, options));
    }
  return d;
}

/// Per-category sums of fine precision and recall.
struct ScoreSums {
  std::uint32_t pairs = 0, chosen = 0, better = 0, worse = 0;
  double chosen_direct_p = 0, chosen_direct_r = 0, chosen_transitive_p = 0, chosen_transitive_r = 0;
  double all_direct_p = 0, all_direct_r = 0, all_chosen_p = 0, all_chosen_r = 0;
  void add_to(ScoreSums& total) const {
    total.pairs += pairs;
    total.chosen += chosen;
    total.better += better;
    total.worse += worse;
    total.chosen_direct_p += chosen_direct_p;
    total.chosen_direct_r += chosen_direct_r;
    total.chosen_transitive_p += chosen_transitive_p;
    total.chosen_transitive_r += chosen_transitive_r;
    total.all_direct_p += all_direct_p;
    total.all_direct_r += all_direct_r;
    total.all_chosen_p += all_chosen_p;
    total.all_chosen_r += all_chosen_r;
  }
  [[nodiscard]] schema::TransitiveScoreRow row(std::uint32_t category) const {
    const double c = std::max<double>(1, chosen), a = std::max<double>(1, pairs);
    return {category,
            pairs,
            chosen,
            better,
            worse,
            chosen_direct_p / c,
            chosen_direct_r / c,
            chosen_transitive_p / c,
            chosen_transitive_r / c,
            all_direct_p / a,
            all_direct_r / a,
            all_chosen_p / a,
            all_chosen_r / a};
  }
};

/// One pair the transitive rule chose.
struct ChosenPair {
  std::uint32_t source = 0, target = 0;
  double direct = 0;
  BridgePath bridge;
};

void copy_name(char* out, std::size_t size, const std::string& name) {
  std::memset(out, 0, size);
  std::memcpy(out, name.data(), std::min(name.size(), size - 1));
}

}  // namespace

std::string describe_analysis_parameters(const AnalysisRunOptions& o, std::size_t k, const std::vector<std::string>& analyses) {
  using storage::exact_number;
  std::string names;
  for (const std::string& a : analyses) names += (names.empty() ? "" : ",") + a;
  std::map<std::string, std::string> p;
  p["analyses"] = names;
  p["distance"] = topomorph::to_string(o.distance.kind);
  p["distance.coverage"] = to_string(o.coverage);
  p["distance.uncovered_weight"] = exact_number(o.distance.uncovered_weight);
  p["missing"] = "largest-finite";
  p["retrieval.k"] = std::to_string(o.retrieval_k);
  p["clusters.cut"] = o.cluster_count == 0 ? "silhouette" : "count";
  p["clusters.count"] = std::to_string(o.cluster_count);
  p["clusters.max_clusters"] = std::to_string(o.max_clusters);
  p["k_medoids.k"] = std::to_string(k);
  p["k_medoids.max_swaps"] = std::to_string(KMedoidsOptions{}.max_swaps);
  p["embedding.max_edge_quantile"] = exact_number(o.edge_quantile);
  p["embedding.max_edge_distance"] = exact_number(o.max_edge_distance);
  p["embedding.mds_seed"] = std::to_string(MdsOptions{}.seed);
  p["parts.sets"] = to_string(o.part_sets);
  p["parts.link_weights"] = o.similarity_links ? "similarity" : "uniform";
  p["parts.links_per_part"] = std::to_string(o.part_graph.links_per_part);
  p["parts.inflation"] = exact_number(o.mcl.inflation);
  p["parts.self_loop"] = exact_number(o.mcl.self_loop);
  p["parts.prune_below"] = exact_number(o.mcl.prune_below);
  p["parts.max_entries"] = std::to_string(o.mcl.max_entries);
  p["parts.max_iterations"] = std::to_string(o.mcl.max_iterations);
  p["parts.tolerance"] = exact_number(o.mcl.tolerance);
  p["transitive.bridges"] = std::to_string(o.bridges);
  p["transitive.max_hops"] = std::to_string(o.transitive.max_hops);
  p["transitive.path_ratio"] = exact_number(o.transitive.path_ratio);
  p["transitive.poor_distance"] = exact_number(o.transitive.poor_distance);
  std::string text;
  for (const auto& [key, value] : p) text += key + "=" + value + "\n";
  return text;
}

AnalysisRunSummary run_analysis(const AnalysisRunOptions& o) {
  TOPOMORPH_CHECK(o.retrieval_k >= 1, "--retrieval-k must be at least 1");
  TOPOMORPH_CHECK(o.bridges >= 1, "--bridges must be at least 1");
  TOPOMORPH_CHECK(o.max_clusters >= 2, "--max-clusters must be at least 2");
  TOPOMORPH_CHECK(o.edge_quantile >= 0.0 && o.edge_quantile <= 1.0, "--edge-quantile must be in [0, 1]");
  TOPOMORPH_CHECK(o.transitive.max_hops >= 2 && o.transitive.max_hops <= 255, "--max-hops must be in [2, 255]");
  (void)collection_distance({}, o.distance);  // rejects a bad uncovered weight before any work
  Steps steps(o.quiet);
  AnalysisRunSummary summary;
  const std::vector<std::string> analyses = selected_analyses(o.analyses);

  std::unique_ptr<storage::StoreReader> reader;
  try {
    reader = storage::StoreReader::open(o.results);
  } catch (const MissingInput& e) {
    throw MissingInput(
        fmt::format("{} (`topomorph allpairs --collection DIR --out {}` computes a store)", e.what(), o.results.string()));
  }
  const storage::AllPairsManifest& store = reader->manifest();
  const std::uint32_t n = reader->shape_count();
  if (reader->pairs_committed() == 0)
    throw MissingInput(
        fmt::format("{}: the store holds no computed pairs yet; run `topomorph allpairs --collection DIR --out {}` first",
                    o.results.string(), o.results.string()));
  summary.partial = reader->pairs_committed() < reader->pair_total();
  if (summary.partial && !o.quiet)
    spdlog::warn("analyze: the store holds {} of {} pairs; missing pairs count as the largest distance measured",
                 reader->pairs_committed(), reader->pair_total());

  // ---- what is known of the shapes -----------------------------------------------------------
  const std::vector<StructureGraph> graphs = storage::store_graphs(store);
  const storage::StoreLabels labels = storage::find_store_labels(store, graphs);
  summary.labels_problem = labels.labels_problem;
  storage::AnalysisShapes shapes;
  for (const auto& s : store.shapes) shapes.names.push_back(s.name);
  {
    std::set<std::string> names;
    for (const std::string& c : labels.categories)
      if (!c.empty()) names.insert(c);
    shapes.category_names.assign(names.begin(), names.end());
    for (const std::string& c : labels.categories)
      shapes.category.push_back(
          c.empty() ? schema::kNoCategory
                    : static_cast<std::uint32_t>(std::lower_bound(shapes.category_names.begin(), shapes.category_names.end(), c) -
                                                 shapes.category_names.begin()));
  }
  const bool has_categories = !shapes.category_names.empty();
  const bool has_labels = !labels.part_labels.empty();
  if (o.part_sets == PartSets::Category && !has_categories)
    throw InvalidInput("--part-sets category: the store's shapes have no known categories (README \"Collection analyses\")");
  const std::size_t k = std::clamp<std::size_t>(
      o.k != 0 ? o.k
               : (has_categories ? shapes.category_names.size()
                                 : static_cast<std::size_t>(std::lround(std::sqrt(static_cast<double>(n) / 2.0)))),
      1, n);

  storage::AnalysisManifest manifest;
  manifest.analyses = analyses;
  manifest.distance = topomorph::to_string(o.distance.kind);
  manifest.parameters = describe_analysis_parameters(o, k, analyses);
  manifest.collection_fingerprint = store.fingerprint();
  manifest.allpairs_run_fingerprint = store.run_fingerprint();
  manifest.method = store.method;
  manifest.seed = store.seed;
  manifest.shape_count = n;
  manifest.pair_total = reader->pair_total();
  manifest.source_pairs = reader->pairs_committed();
  if (reader->has_results()) {
    const storage::Journal journal = storage::read_journal(o.results / schema::kJournalFile);
    if (const storage::JournalEntry* e = storage::last_publish(journal, schema::kResultsFile))
      manifest.source_results_hash = e->hash;
  }
  manifest.category_source = storage::to_string(labels.category_source);
  manifest.has_part_labels = has_labels;
  manifest.tool_version = TOPOMORPH_VERSION;
  storage::AnalysisWriter writer = storage::AnalysisWriter::create(o.results, manifest);
  writer.write_shapes(shapes);
  steps.done("shapes", fmt::format("{} shapes, {} categories ({}), part labels {}", n, shapes.category_names.size(),
                                   manifest.category_source, has_labels ? "read" : "not used: " + labels.labels_problem));

  // ---- pass 1: the per-pair inputs of the distances, one store row at a time --------------------
  const StoreDistances inputs(store, o.coverage);
  std::vector<double> directed(std::size_t{n} * n, kNaN), uncovered(std::size_t{n} * n, kNaN);
  for (std::uint32_t i = 0; i < n; ++i) {
    directed[std::size_t{i} * n + i] = uncovered[std::size_t{i} * n + i] = 0.0;
    for (const storage::PairRecord& r : reader->row_pairs(i)) {
      ++summary.pairs_read;
      summary.part_pairs_read += r.part_pairs.size();
      if (!r.ok) continue;
      const PairDistanceInputs x = inputs.inputs(r);
      directed[std::size_t{i} * n + r.target] = x.energy_forward;
      directed[std::size_t{r.target} * n + i] = x.energy_backward;
      uncovered[std::size_t{i} * n + r.target] = x.uncovered_source;
      uncovered[std::size_t{r.target} * n + i] = x.uncovered_target;
    }
  }
  steps.done("pass 1 (energies, uncovered shares)", fmt::format("{} pairs", summary.pairs_read));

  const DistanceMatrix d = distance_matrix(*reader, directed, uncovered, o.distance);
  writer.write_distance(d.values(), uncovered, o.distance.uncovered_weight, to_string(o.coverage));
  // Ranking scores of every distance when categories are known (issue 12's table).
  std::vector<schema::RetrievalRow> retrieval;
  if (has_categories) {
    for (const CollectionDistance kind :
         {CollectionDistance::Energy, CollectionDistance::MeanEnergy, CollectionDistance::Covered}) {
      const CollectionDistanceOptions options{.kind = kind, .uncovered_weight = o.distance.uncovered_weight};
      const RetrievalScore score =
          score_retrieval(kind == o.distance.kind ? d : distance_matrix(*reader, directed, uncovered, options), labels.categories,
                          {.k = o.retrieval_k});
      const auto add = [&](const CategoryRetrieval& c, std::uint32_t category) {
        schema::RetrievalRow row;
        copy_name(row.distance, sizeof row.distance, topomorph::to_string(kind));
        row.category = category;
        row.queries = static_cast<std::uint32_t>(c.queries);
        row.nearest_accuracy = c.nearest_accuracy;
        row.precision_at_k = c.precision_at_k;
        retrieval.push_back(row);
      };
      for (std::uint32_t c = 0; c < shapes.category_names.size(); ++c)
        for (const CategoryRetrieval& r : score.categories)
          if (r.category == shapes.category_names[c]) add(r, c);
      add(score.all, schema::kNoCategory);
    }
  }
  writer.write_retrieval(o.retrieval_k, retrieval);
  directed = {};
  steps.done("distance",
             fmt::format("{}, {} of {} pairs missing", manifest.distance, d.missing_count() / 2, reader->pair_total()));

  // ---- analyses of the matrix ----------------------------------------------------------------
  storage::ShapeClusterRecord clusters;
  if (has(analyses, schema::kAnalysisClusters)) {
    ShapeClusterOptions co;
    co.max_clusters = o.max_clusters;
    if (o.cluster_count > 0 || n < 3) {
      co.cut = ClusterCut::Count;
      co.count = std::min<std::size_t>(n, std::max<std::size_t>(1, o.cluster_count));
    }
    const ShapeClusters c = cluster_shapes(d, co);
    clusters.count = static_cast<std::uint32_t>(c.count);
    clusters.silhouette = c.silhouette;
    clusters.cut = co.cut == ClusterCut::Count ? "count" : "silhouette";
    for (std::size_t x : c.cluster) clusters.cluster.push_back(static_cast<std::uint32_t>(x));
    for (const DendrogramMerge& m : c.dendrogram)
      clusters.dendrogram.push_back(
          {static_cast<std::uint32_t>(m.a), static_cast<std::uint32_t>(m.b), m.height, static_cast<std::uint32_t>(m.size)});
    for (const auto& [count, s] : c.silhouette_by_count) clusters.silhouettes.push_back({static_cast<std::uint32_t>(count), s});
    writer.write_clusters(clusters);
    steps.done("shape clusters", fmt::format("{} clusters, silhouette {:.3f}", c.count, c.silhouette));
  }
  if (has(analyses, schema::kAnalysisMedoids)) {
    std::vector<schema::MedoidRow> rows;
    const auto add = [&](schema::MedoidSet set, std::uint32_t group, const Medoid& m) {
      rows.push_back({static_cast<std::uint8_t>(set), group, static_cast<std::uint32_t>(m.shape),
                      static_cast<std::uint32_t>(m.members), static_cast<std::uint32_t>(m.missing), m.distance_sum});
    };
    std::vector<std::size_t> everyone(n);
    std::iota(everyone.begin(), everyone.end(), std::size_t{0});
    add(schema::MedoidSet::All, 0, medoid(d, everyone));
    for (std::uint32_t c = 0; c < shapes.category_names.size(); ++c) {
      std::vector<std::size_t> members;
      for (std::uint32_t i = 0; i < n; ++i)
        if (shapes.category[i] == c) members.push_back(i);
      add(schema::MedoidSet::Category, c, medoid(d, members));
    }
    std::vector<std::size_t> group(clusters.cluster.begin(), clusters.cluster.end());
    const std::vector<Medoid> per_cluster = group_medoids(d, group);
    for (std::size_t g = 0; g < per_cluster.size(); ++g)
      add(schema::MedoidSet::Cluster, static_cast<std::uint32_t>(g), per_cluster[g]);
    const KMedoidsResult km = k_medoids(d, {.k = k});
    storage::KMedoidsRecord record;
    for (std::size_t m : km.medoids) record.medoids.push_back(static_cast<std::uint32_t>(m));
    for (std::size_t a : km.assignment) record.assignment.push_back(static_cast<std::uint32_t>(a));
    record.cost = km.cost;
    record.build_cost = km.build_cost;
    record.swaps = km.swaps;
    record.converged = km.converged;
    writer.write_medoids(rows, record);
    steps.done("medoids", fmt::format("{} sets, k-medoids k = {} ({} swaps)", rows.size(), k, km.swaps));
  }
  if (has(analyses, schema::kAnalysisEmbedding)) {
    const ExplorationMap map =
        exploration_map(d, {.max_edge_distance = o.max_edge_distance, .max_edge_quantile = o.edge_quantile});
    storage::EmbeddingRecord e;
    for (const Vec2& p : map.embedding.points) e.points.insert(e.points.end(), {p.x(), p.y()});
    for (const MapEdge& m : map.edges)
      e.edges.push_back({static_cast<std::uint32_t>(m.a), static_cast<std::uint32_t>(m.b), m.distance});
    for (std::size_t r : map.representative) e.representative.push_back(static_cast<std::uint32_t>(r));
    e.stress = map.stress;
    e.eigenvalue_1 = map.embedding.eigenvalues[0];
    e.eigenvalue_2 = map.embedding.eigenvalues[1];
    e.edge_threshold = map.edge_threshold;
    e.edge_quantile = o.edge_quantile;
    e.delaunay_edges = map.delaunay_edge_count;
    e.products = map.embedding.products;
    e.converged = map.embedding.converged;
    writer.write_embedding(e);
    steps.done("embedding",
               fmt::format("stress {:.3f}, {} of {} Delaunay edges kept", map.stress, map.edges.size(), map.delaunay_edge_count));
  }

  // ---- transitive: the rule applied to every pair, from one bridge search per shape -------------
  const bool transitive = has(analyses, schema::kAnalysisTransitive);
  std::vector<ChosenPair> chosen;
  storage::TransitiveSummary ts;
  std::unordered_set<std::uint64_t> edges_needed;  // canonical pair indices on chosen paths
  std::unordered_map<std::uint64_t, std::size_t> chosen_index;
  if (transitive) {
    const BridgeGraph graph(d, {.neighbours = o.bridges});
    ts.max_hops = static_cast<std::uint32_t>(o.transitive.max_hops);
    ts.bridges = static_cast<std::uint32_t>(o.bridges);
    ts.path_ratio = o.transitive.path_ratio;
    ts.poor_distance = o.transitive.poor_distance;
    for (std::uint32_t s = 0; s < n; ++s) {
      const BridgesFrom from = find_bridges_from(graph, s, o.transitive.max_hops);
      for (std::uint32_t t = s + 1; t < n; ++t) {
        ++ts.pairs_considered;
        if (!from.found(t)) continue;
        ++ts.pairs_with_bridge;
        BridgePath path = from.path(t);
        if (!chooses_bridge(d(s, t), path, o.transitive)) continue;
        for (std::size_t h = 0; h + 1 < path.shapes.size(); ++h)
          edges_needed.insert(
              pair_index(std::min(path.shapes[h], path.shapes[h + 1]), std::max(path.shapes[h], path.shapes[h + 1]), n));
        chosen_index.emplace(pair_index(s, t, n), chosen.size());
        chosen.push_back({s, t, d(s, t), std::move(path)});
      }
    }
    ts.pairs_chosen = chosen.size();
    steps.done("bridge paths",
               fmt::format("{} pairs, {} with a bridge, {} chosen", ts.pairs_considered, ts.pairs_with_bridge, ts.pairs_chosen));
  }

  // ---- pass 2: the correspondences the part graphs, bridges and scores need -----------------------
  const bool parts = has(analyses, schema::kAnalysisParts);
  const bool evaluate = transitive && has_labels && has_categories;
  // Co-analysed sets: per category (shapes without one together), or the whole collection.
  const bool per_category = has_categories && o.part_sets != PartSets::All;
  std::vector<std::uint32_t> set_category;  // per set: its category or kNoCategory
  std::vector<std::vector<std::uint32_t>> set_members;
  std::vector<std::uint32_t> set_of(n), local(n);
  if (per_category) {
    std::map<std::uint32_t, std::size_t> index;  // category (kNoCategory last) → set
    for (std::uint32_t i = 0; i < n; ++i) index.emplace(shapes.category[i], 0);
    for (auto& [c, s] : index) {
      s = set_category.size();
      set_category.push_back(c);
    }
    set_members.resize(set_category.size());
    for (std::uint32_t i = 0; i < n; ++i) set_of[i] = static_cast<std::uint32_t>(index.at(shapes.category[i]));
  } else {
    set_category.push_back(schema::kNoCategory);
    set_members.resize(1);
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    local[i] = static_cast<std::uint32_t>(set_members[set_of[i]].size());
    set_members[set_of[i]].push_back(i);
  }
  std::vector<PartGraphBuilder> builders;
  std::vector<PairSimilarity> similarity;
  if (parts)
    for (const auto& members : set_members) {
      std::vector<std::size_t> part_counts, ids(members.begin(), members.end());
      for (std::uint32_t i : members) part_counts.push_back(store.shapes[i].part_count);
      builders.emplace_back(part_counts, o.part_graph);
      similarity.push_back(o.similarity_links ? pair_similarity(d, ids) : PairSimilarity{});
    }
  std::unordered_map<std::uint64_t, std::vector<PartPair>> edge_pairs;
  std::vector<ScoreSums> sums(shapes.category_names.size());
  std::vector<PairScore> chosen_direct(chosen.size());
  std::vector<bool> evaluated;  // same-category pairs scored in the pass (the others were never computed)
  if (evaluate) evaluated.assign(pair_count(n), false);
  const auto same_category = [&](std::uint32_t i, std::uint32_t j) {
    return shapes.category[i] != schema::kNoCategory && shapes.category[i] == shapes.category[j];
  };
  // A same-category pair's direct correspondence against the labels (an empty one when it failed
  // or is missing); a chosen pair's transitive score is added once it is composed.
  const auto score_direct = [&](std::uint32_t i, std::uint32_t j, const std::vector<PartPair>& pairs) {
    const PairScore direct = evaluate_pair(pairs, labels.part_labels[i], labels.part_labels[j]).fine;
    ScoreSums& s = sums[shapes.category[i]];
    ++s.pairs;
    s.all_direct_p += direct.precision;
    s.all_direct_r += direct.recall;
    if (const auto it = chosen_index.find(pair_index(i, j, n)); it != chosen_index.end())
      chosen_direct[it->second] = direct;
    else {
      s.all_chosen_p += direct.precision;
      s.all_chosen_r += direct.recall;
    }
  };
  if (parts || transitive) {
    for (std::uint32_t i = 0; i < n; ++i)
      for (const storage::PairRecord& r : reader->row_pairs(i)) {
        ++summary.pairs_read;
        summary.part_pairs_read += r.part_pairs.size();
        const std::uint32_t j = r.target;
        const std::uint64_t key = pair_index(i, j, n);
        const bool for_parts = parts && r.ok && set_of[i] == set_of[j];
        const bool for_edge = r.ok && edges_needed.contains(key);
        const bool for_score = evaluate && same_category(i, j);
        if (!for_parts && !for_edge && !for_score) continue;
        const std::vector<PartPair> pairs = storage::correspondence_pairs(r);
        if (for_parts) {
          // A pair too dissimilar for its weight to be a normal number carries no link.
          const double w = similarity[set_of[i]](d(i, j));
          if (w > std::numeric_limits<double>::min()) builders[set_of[i]].add_pair(local[i], local[j], pairs, w);
        }
        if (for_edge) edge_pairs.emplace(key, pairs);
        if (for_score) {
          evaluated[key] = true;
          score_direct(i, j, pairs);
        }
      }
    if (evaluate)
      for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t j = i + 1; j < n; ++j)
          if (same_category(i, j) && !evaluated[pair_index(i, j, n)]) score_direct(i, j, {});
    steps.done("pass 2 (correspondences)", fmt::format("{} pairs read in all", summary.pairs_read));
  }

  if (parts) {
    storage::PartClassRecord record;
    record.shape_offsets.push_back(0);
    for (std::uint32_t i = 0; i < n; ++i)
      record.shape_offsets.push_back(record.shape_offsets.back() + store.shapes[i].part_count);
    record.part_class.assign(record.shape_offsets.back(), 0);
    std::vector<CategoryScore> scores;  // per category, in category order
    std::uint32_t class_begin = 0;
    std::size_t total_classes = 0;
    for (std::size_t set = 0; set < builders.size(); ++set) {
      schema::PartSetRow row;
      row.category = set_category[set];
      row.shapes = static_cast<std::uint32_t>(set_members[set].size());
      row.pairs = builders[set].pairs_added();
      row.part_pairs = builders[set].links_streamed();
      const PartGraph graph = builders[set].build();
      row.links = graph.link_count();
      const PartClusters classes = cluster_parts(graph, o.mcl);
      row.class_begin = class_begin;
      row.classes = static_cast<std::uint32_t>(classes.count);
      row.iterations = static_cast<std::uint32_t>(classes.iterations);
      row.converged = classes.converged ? 1 : 0;
      for (std::size_t m = 0; m < set_members[set].size(); ++m) {
        const std::uint32_t shape = set_members[set][m];
        for (std::uint32_t p = 0; p < store.shapes[shape].part_count; ++p)
          record.part_class[record.shape_offsets[shape] + p] =
              class_begin + static_cast<std::uint32_t>(classes.cluster[graph.node(m, PartId(p))]);
      }
      class_begin += row.classes;
      total_classes += classes.count;
      record.sets.push_back(row);
      if (has_labels && has_categories) {
        std::vector<PartLabels> set_labels;
        std::vector<std::string> set_categories;
        for (std::uint32_t shape : set_members[set]) {
          set_labels.push_back(labels.part_labels[shape]);
          set_categories.push_back(labels.categories[shape]);
        }
        for (const CategoryScore& c : score_part_classes(graph, classes.cluster, set_labels, set_categories).categories)
          scores.push_back(c);
      }
    }
    if (!scores.empty()) {
      double precision = 0, recall = 0;
      std::uint64_t pairs = 0;
      for (std::uint32_t c = 0; c < shapes.category_names.size(); ++c)
        for (const CategoryScore& s : scores)
          if (s.category == shapes.category_names[c]) {
            record.scores.push_back({c, s.pairs, s.coarse.precision, s.coarse.recall});
            precision += s.coarse.precision;
            recall += s.coarse.recall;
            pairs += s.pairs;
          }
      const auto rows = static_cast<double>(record.scores.size());
      record.scores.push_back({schema::kNoCategory, pairs, precision / rows, recall / rows});
    }
    writer.write_parts(record);
    steps.done("part classes", fmt::format("{} sets, {} classes", builders.size(), total_classes));
  }

  if (transitive) {
    const CorrespondenceLookup lookup = [&](std::size_t from, std::size_t to) {
      const auto it = edge_pairs.find(pair_index(std::min(from, to), std::max(from, to), n));
      if (it == edge_pairs.end())
        throw StoreError(fmt::format("{}: the correspondence of pair ({}, {}) on a bridge path is not in the store",
                                     o.results.string(), from, to));
      if (from < to) return it->second;
      std::vector<PartPair> out;
      out.reserve(it->second.size());
      for (const auto& [a, b] : it->second) out.emplace_back(b, a);
      return out;
    };
    // Composed twice, to size the tables and then to write them, so no composed correspondence is
    // kept for long (the bridge correspondences are the only ones held).
    std::uint64_t path_total = 0, part_pair_total = 0;
    for (std::size_t c = 0; c < chosen.size(); ++c) {
      const ChosenPair& x = chosen[c];
      const std::vector<PartPair> composed = compose_along(x.bridge, lookup);
      path_total += x.bridge.shapes.size();
      part_pair_total += composed.size();
      if (evaluate && same_category(x.source, x.target)) {
        const PairScore t = evaluate_pair(composed, labels.part_labels[x.source], labels.part_labels[x.target]).fine;
        const PairScore& direct = chosen_direct[c];
        ScoreSums& s = sums[shapes.category[x.source]];
        ++s.chosen;
        s.chosen_direct_p += direct.precision;
        s.chosen_direct_r += direct.recall;
        s.chosen_transitive_p += t.precision;
        s.chosen_transitive_r += t.recall;
        s.all_chosen_p += t.precision;
        s.all_chosen_r += t.recall;
        const double gain = (t.precision + t.recall) - (direct.precision + direct.recall);
        s.better += gain > 1e-9 ? 1 : 0;
        s.worse += gain < -1e-9 ? 1 : 0;
      }
    }
    writer.begin_transitive(ts, path_total, part_pair_total);
    for (const ChosenPair& x : chosen)
      writer.add_transitive(x.source, x.target, x.direct, x.bridge.cost, x.bridge.shapes, compose_along(x.bridge, lookup));
    std::vector<schema::TransitiveScoreRow> scores;
    if (evaluate) {
      ScoreSums total;
      for (std::uint32_t c = 0; c < sums.size(); ++c) {
        if (sums[c].pairs == 0) continue;
        scores.push_back(sums[c].row(c));
        sums[c].add_to(total);
      }
      scores.push_back(total.row(schema::kNoCategory));
    }
    writer.end_transitive(scores);
    steps.done("transitive correspondences", fmt::format("{} composed part pairs", part_pair_total));
  }

  writer.publish();
  summary.file = o.results / schema::kAnalysisDir / schema::kAnalysisFile;
  std::error_code ec;
  summary.file_bytes = fs::file_size(summary.file, ec);
  steps.done("published", summary.file.string());
  summary.seconds = steps.seconds;
  return summary;
}

}  // namespace topomorph::engine
