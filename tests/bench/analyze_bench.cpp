// SPDX-License-Identifier: GPL-3.0-or-later
// Collection analyses (issue 12), measured.
//
//   topomorph_analyze_bench quality [--seeds 2026,1,2] [--cache DIR] [--fresh]
//       On generated collections (15 shapes per category, all five categories mixed): the ranking
//       table of every collection distance, the medoids, shape clusters and exploration map, the
//       transitive correspondences, and the co-analysis precision (thesis Table 3.2) for GeoTopo and
//       the baseline. Per-pair inputs (GeoTopo over all pairs, ~3 min per seed on one core) are
//       cached in DIR (default /tmp/topomorph-analyze-cache; --fresh recomputes them, needed after a
//       change of the matchers).
//   topomorph_analyze_bench scale [--shapes 2000]
//       Time and peak memory of every analysis on a synthetic collection of n shapes: each step runs
//       in a forked child whose peak RSS is reported (the input alone is measured first), twice, and
//       the result digests of the two runs are compared (the study of `topomorph bench analyze`,
//       engine/cli/analysis_scale.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "core/collection/bridge_paths.h"
#include "core/collection/collection_distance.h"
#include "core/collection/exploration_map.h"
#include "core/collection/k_medoids.h"
#include "core/collection/medoids.h"
#include "core/collection/pair_similarity.h"
#include "core/collection/part_class_scores.h"
#include "core/collection/part_clusters.h"
#include "core/collection/part_graph.h"
#include "core/collection/retrieval_scores.h"
#include "core/collection/shape_clusters.h"
#include "core/collection/transitive_correspondence.h"
#include "core/collection/uncovered_share.h"
#include "core/evaluation/precision_recall.h"
#include "engine/cli/analysis_scale.h"
#include "tests/bench/analyze_inputs.h"

namespace topomorph::bench {
namespace {

// ================================================================================================
// Quality on generated collections
// ================================================================================================

struct QualityOptions {
  std::vector<std::uint64_t> seeds{2026, 1, 2};
  std::string cache = "/tmp/topomorph-analyze-cache";
  bool fresh = false;  // recompute the pair inputs even when cached
  TransitiveOptions transitive{};
  std::size_t bridge_neighbours = 16;
  MarkovClusteringOptions mcl{};
  bool weighted_links = true;  // co-analysis links weighted by shape similarity
};

// The collections studied, in the order of --seeds.
using Collections = std::vector<std::pair<std::uint64_t, CollectionInputs>>;

// One distance under study: its name and how it is computed from a pair's stored inputs.
struct DistanceSpec {
  std::string name;
  CollectionDistanceOptions options;
  CoverageRule rule = CoverageRule::Balanced;
};

std::vector<DistanceSpec> distance_specs() {
  return {{"energy (thesis)", {.kind = CollectionDistance::Energy}},
          {"mean-energy", {.kind = CollectionDistance::MeanEnergy}},
          {"covered, part rule", {.kind = CollectionDistance::Covered}, CoverageRule::UnmatchedParts},
          {"covered (default)", {.kind = CollectionDistance::Covered}}};
}

DistanceMatrix distance_matrix(const CollectionInputs& in, const DistanceSpec& spec) {
  std::vector<IdVector<PartId, double>> samples;
  for (const CollectionShape& s : in.shapes) samples.push_back(structure_samples(s.shape.graph));
  DistanceMatrix d(in.shapes.size());
  for (const PairInputs& p : in.geotopo) {
    const UncoveredShares u = uncovered_shares(samples[p.source], samples[p.target], p.pairs, spec.rule);
    const PairDistanceInputs x{p.energy, p.energy_forward, p.energy_backward, u.source, u.target};
    d.set_symmetric(p.source, p.target, collection_distance(x, spec.options));
  }
  return d;
}

std::vector<std::string> categories_of(const CollectionInputs& in) {
  std::vector<std::string> out;
  for (const CollectionShape& s : in.shapes) out.emplace_back(to_string(s.category));
  return out;
}

void print_ranking(const Collections& inputs) {
  std::printf("\n## Ranking: nearest-neighbour category accuracy (1-NN) / precision at 5, all categories mixed\n");
  std::printf("%-20s %6s | %-11s %-11s %-11s %-11s %-11s | %-11s\n", "distance", "seed", "chair", "table", "bed", "velocipede",
              "airplane", "all");
  for (const DistanceSpec& spec : distance_specs()) {
    for (const auto& [seed, in] : inputs) {
      const RetrievalScore r = score_retrieval(distance_matrix(in, spec), categories_of(in));
      std::printf("%-20s %6llu |", spec.name.c_str(), static_cast<unsigned long long>(seed));
      for (const CategoryRetrieval& c : r.categories) std::printf(" %.2f / %.2f", c.nearest_accuracy, c.precision_at_k);
      std::printf(" | %.3f / %.3f\n", r.all.nearest_accuracy, r.all.precision_at_k);
    }
  }
}

double purity(const std::vector<std::size_t>& cluster, const std::vector<std::string>& categories) {
  std::map<std::size_t, std::map<std::string, std::size_t>> counts;
  for (std::size_t i = 0; i < cluster.size(); ++i) ++counts[cluster[i]][categories[i]];
  std::size_t majority = 0;
  for (const auto& [c, by_category] : counts) {
    std::size_t best = 0;
    for (const auto& [name, count] : by_category) best = std::max(best, count);
    majority += best;
  }
  return static_cast<double>(majority) / static_cast<double>(cluster.size());
}

void print_medoids_and_map(const CollectionInputs& in, std::uint64_t seed) {
  const DistanceMatrix d = distance_matrix(in, distance_specs().back());
  const std::vector<std::string> categories = categories_of(in);
  std::vector<std::size_t> everyone(in.shapes.size());
  std::iota(everyone.begin(), everyone.end(), std::size_t{0});
  std::printf("\n## Seed %llu: topological medoids (covered distance)\n", static_cast<unsigned long long>(seed));
  const Medoid all = medoid(d, everyone);
  std::printf("whole set: %s (distance sum %.3f over %zu shapes)\n", in.shapes[all.shape].name.c_str(), all.distance_sum,
              all.members);
  for (const LabelMedoid& m : label_medoids(d, categories))
    std::printf("%-11s %s (mean distance to the other %zu: %.4f)\n", m.label.c_str(), in.shapes[m.medoid.shape].name.c_str(),
                m.medoid.members - 1, m.medoid.distance_sum / static_cast<double>(m.medoid.members - 1));
  const KMedoidsResult km = k_medoids(d, {.k = 5});
  std::printf("5-medoids (PAM BUILD + FastPAM1 SWAP, %zu swaps, cost %.3f → %.3f):", km.swaps, km.build_cost, km.cost);
  for (std::size_t m : km.medoids) std::printf(" %s", in.shapes[m].name.c_str());
  std::printf("; category purity %.3f\n", purity(km.assignment, categories));
  const ShapeClusters sc = cluster_shapes(d);
  std::printf(
      "shape clusters (average linkage, silhouette cut): %zu clusters, mean silhouette %.3f, category purity %.3f; medoids:",
      sc.count, sc.silhouette, purity(sc.cluster, categories));
  for (const Medoid& m : group_medoids(d, sc.cluster)) std::printf(" %s(%zu)", in.shapes[m.shape].name.c_str(), m.members);
  std::printf("\n");
  // The map keeps Delaunay edges up to the median distance of the triangulation's edges.
  const ExplorationMap map = exploration_map(d, {.max_edge_quantile = 0.5});
  const double threshold = map.edge_threshold;
  std::size_t same = 0;
  for (const MapEdge& e : map.edges) same += categories[e.a] == categories[e.b] ? 1 : 0;
  std::printf(
      "exploration map: MDS eigenvalues %.4f %.4f (%zu products, %s), Kruskal stress-1 %.3f; %zu Delaunay edges, %zu kept at "
      "d ≤ %.4f (median), %.0f%% of them within a category\n",
      map.embedding.eigenvalues[0], map.embedding.eigenvalues[1], map.embedding.products,
      map.embedding.converged ? "converged" : "NOT converged", map.stress, map.delaunay_edge_count, map.edges.size(), threshold,
      100.0 * static_cast<double>(same) / static_cast<double>(std::max<std::size_t>(1, map.edges.size())));
}

// Reads a pair's stored GeoTopo correspondence in either direction.
std::vector<PartPair> lookup(const CollectionInputs& in, std::size_t from, std::size_t to) {
  const PairInputs& p = in.geotopo[in.geotopo_index(std::min(from, to), std::max(from, to))];
  if (from < to) return p.pairs;
  std::vector<PartPair> out;
  for (const auto& [a, b] : p.pairs) out.emplace_back(b, a);
  return out;
}

struct TransitiveTally {
  std::size_t pairs = 0, chosen = 0, better = 0, worse = 0;
  double direct_p = 0, direct_r = 0, transitive_p = 0, transitive_r = 0;
  double all_direct_p = 0, all_direct_r = 0, all_chosen_p = 0, all_chosen_r = 0;
};

void print_transitive(const Collections& inputs, const QualityOptions& o) {
  std::printf(
      "\n## Transitive correspondence (bridges on the covered distance, %zu nearest per shape, ≤ %zu hops; chosen when the "
      "path's "
      "summed distance < %.2f × direct and direct ≥ %.3f); fine P / R over same-category pairs\n",
      o.bridge_neighbours, o.transitive.max_hops, o.transitive.path_ratio, o.transitive.poor_distance);
  std::printf("%6s %6s %7s | %-15s %-15s | %7s %6s | %-15s %-15s\n", "seed", "pairs", "chosen", "direct (chosen)", "transitive",
              "better", "worse", "all: direct", "all: with rule");
  for (const auto& [seed, in] : inputs) {
    const DistanceMatrix d = distance_matrix(in, distance_specs().back());
    const BridgeGraph graph(d, {.neighbours = o.bridge_neighbours});
    const CorrespondenceLookup look = [&in](std::size_t from, std::size_t to) { return lookup(in, from, to); };
    TransitiveTally t;
    for (std::size_t i = 0; i < in.shapes.size(); ++i)
      for (std::size_t j = i + 1; j < in.shapes.size(); ++j) {
        if (in.shapes[i].category != in.shapes[j].category) continue;
        const TransitiveCorrespondence tc = transitive_correspondence(d, graph, i, j, look, o.transitive);
        const PairEvaluation direct = evaluate_pair(tc.direct, in.shapes[i].shape.labels, in.shapes[j].shape.labels);
        const PairEvaluation chosen = evaluate_pair(tc.chosen(), in.shapes[i].shape.labels, in.shapes[j].shape.labels);
        ++t.pairs;
        t.all_direct_p += direct.fine.precision;
        t.all_direct_r += direct.fine.recall;
        t.all_chosen_p += chosen.fine.precision;
        t.all_chosen_r += chosen.fine.recall;
        if (!tc.is_transitive) continue;
        ++t.chosen;
        t.direct_p += direct.fine.precision;
        t.direct_r += direct.fine.recall;
        t.transitive_p += chosen.fine.precision;
        t.transitive_r += chosen.fine.recall;
        const double gain = (chosen.fine.precision + chosen.fine.recall) - (direct.fine.precision + direct.fine.recall);
        t.better += gain > 1e-9 ? 1 : 0;
        t.worse += gain < -1e-9 ? 1 : 0;
      }
    const double c = static_cast<double>(std::max<std::size_t>(1, t.chosen)), n = static_cast<double>(t.pairs);
    std::printf("%6llu %6zu %7zu | %.3f / %.3f   %.3f / %.3f   | %7zu %6zu | %.3f / %.3f   %.3f / %.3f\n",
                static_cast<unsigned long long>(seed), t.pairs, t.chosen, t.direct_p / c, t.direct_r / c, t.transitive_p / c,
                t.transitive_r / c, t.better, t.worse, t.all_direct_p / n, t.all_direct_r / n, t.all_chosen_p / n,
                t.all_chosen_r / n);
  }
}

// Co-analysis of one category's shapes from its pairs' correspondences, scored as thesis Table 3.2.
CategoryScore co_analysis(const CollectionInputs& in, Category category, const std::vector<PairInputs>& pairs,
                          const DistanceMatrix& d, const QualityOptions& o, std::size_t* classes) {
  std::vector<std::size_t> members, local(in.shapes.size(), in.shapes.size());
  for (std::size_t i = 0; i < in.shapes.size(); ++i)
    if (in.shapes[i].category == category) {
      local[i] = members.size();
      members.push_back(i);
    }
  std::vector<std::size_t> part_counts;
  std::vector<PartLabels> labels;
  std::vector<std::string> categories;
  for (std::size_t i : members) {
    part_counts.push_back(in.shapes[i].shape.graph.part_count());
    labels.push_back(in.shapes[i].shape.labels);
    categories.emplace_back(to_string(category));
  }
  // Pair weights: the similarity exp(−d / median d) of the two shapes within the set.
  const PairSimilarity similarity = pair_similarity(d, members);
  PartGraphBuilder builder(part_counts);
  for (const PairInputs& p : pairs) {
    if (local[p.source] == in.shapes.size() || local[p.target] == in.shapes.size()) continue;
    const double w = o.weighted_links ? similarity(d(p.source, p.target)) : 1.0;
    builder.add_pair(local[p.source], local[p.target], p.pairs, w);
  }
  const PartGraph graph = builder.build();
  const PartClusters clusters = cluster_parts(graph, o.mcl);
  *classes = clusters.count;
  return score_part_classes(graph, clusters.cluster, labels, categories).categories.front();
}

void print_co_analysis(const Collections& inputs, const QualityOptions& o) {
  std::printf(
      "\n## Co-analysis part classes (MCL, inflation %.1f), coarse precision / recall per category (thesis Table 3.2 protocol)\n",
      o.mcl.inflation);
  std::printf("%6s %-11s | %-22s | %-22s | %s\n", "seed", "category", "GeoTopo P / R (classes)", "baseline P / R (classes)",
              "thesis Table 3.2 (ours)");
  const std::map<Category, double> thesis{{Category::Chair, 0.83},
                                          {Category::Table, 0.69},
                                          {Category::Bed, 0.61},
                                          {Category::Airplane, 0.84},
                                          {Category::Velocipede, 0.79}};
  for (const auto& [seed, in] : inputs) {
    const DistanceMatrix d = distance_matrix(in, distance_specs().back());
    std::vector<PairInputs> geotopo_same;
    for (const PairInputs& p : in.geotopo)
      if (in.shapes[p.source].category == in.shapes[p.target].category) geotopo_same.push_back(p);
    double gp = 0, bp = 0;
    for (Category c : kAllCategories) {
      std::size_t gc = 0, bc = 0;
      const CategoryScore g = co_analysis(in, c, geotopo_same, d, o, &gc);
      const CategoryScore b = co_analysis(in, c, in.baseline, d, o, &bc);
      gp += g.coarse.precision;
      bp += b.coarse.precision;
      std::printf("%6llu %-11s | %.3f / %.3f (%3zu)     | %.3f / %.3f (%3zu)     | %.2f\n", static_cast<unsigned long long>(seed),
                  to_string(c), g.coarse.precision, g.coarse.recall, gc, b.coarse.precision, b.coarse.recall, bc, thesis.at(c));
    }
    std::printf("%6llu %-11s | %.3f                  | %.3f                  | %.2f\n", static_cast<unsigned long long>(seed),
                "mean", gp / 5.0, bp / 5.0, (0.83 + 0.69 + 0.61 + 0.84 + 0.79) / 5.0);
  }
}

int run_quality(const QualityOptions& o) {
  Collections inputs;
  for (std::uint64_t seed : o.seeds) {
    CollectionSpec spec;
    spec.seed = seed;
    inputs.emplace_back(seed, load_or_compute_inputs(spec, o.cache, o.fresh, true));
  }
  print_ranking(inputs);
  for (const auto& [seed, in] : inputs) print_medoids_and_map(in, seed);
  print_transitive(inputs, o);
  print_co_analysis(inputs, o);
  return 0;
}

std::vector<std::uint64_t> parse_seeds(const char* text) {
  std::vector<std::uint64_t> out;
  for (const char* p = text; *p != '\0';) {
    char* end = nullptr;
    out.push_back(std::strtoull(p, &end, 10));
    p = *end == ',' ? end + 1 : end;
  }
  return out;
}

}  // namespace
}  // namespace topomorph::bench

int main(int argc, char** argv) {
  using namespace topomorph::bench;
  if (argc < 2 || (std::strcmp(argv[1], "quality") != 0 && std::strcmp(argv[1], "scale") != 0)) {
    std::fprintf(stderr,
                 "usage: %s quality [--seeds 2026,1,2] [--cache DIR] [--fresh] [--path-ratio X] [--poor-distance X] [--max-hops "
                 "L] [--bridges M]\n"
                 "                  [--inflation R] [--unweighted-links]\n"
                 "       %s scale [--shapes 2000] [--inflation R] [--links K] [--max-entries S] [--parts-only]\n",
                 argv[0], argv[0]);
    return 64;
  }
  if (std::strcmp(argv[1], "scale") == 0) {
    // The study itself is shared with `topomorph bench analyze` (engine/cli/analysis_scale.h).
    topomorph::engine::AnalysisScaleOptions scale;
    for (int i = 2; i < argc; ++i) {
      if (std::strcmp(argv[i], "--parts-only") == 0)
        scale.parts_only = true;
      else if (i + 1 == argc)
        break;
      else if (std::strcmp(argv[i], "--shapes") == 0)
        scale.shapes = static_cast<std::size_t>(std::atol(argv[++i]));
      else if (std::strcmp(argv[i], "--inflation") == 0)
        scale.mcl.inflation = std::atof(argv[++i]);
      else if (std::strcmp(argv[i], "--links") == 0)
        scale.links_per_part = static_cast<std::size_t>(std::atol(argv[++i]));
      else if (std::strcmp(argv[i], "--max-entries") == 0)
        scale.mcl.max_entries = static_cast<std::size_t>(std::atol(argv[++i]));
    }
    std::printf("%s", topomorph::engine::scale_table_header(scale).c_str());
    bool same = true;
    (void)topomorph::engine::run_analysis_scale(scale, [&](const topomorph::engine::ScaleStep& step) {
      std::printf("%s", topomorph::engine::scale_table_line(step).c_str());
      std::fflush(stdout);
      same = same && step.repeatable;
    });
    return same ? 0 : 1;
  }
  QualityOptions o;
  for (int i = 2; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--seeds") == 0 && has_value)
      o.seeds = parse_seeds(argv[++i]);
    else if (std::strcmp(argv[i], "--cache") == 0 && has_value)
      o.cache = argv[++i];
    else if (std::strcmp(argv[i], "--path-ratio") == 0 && has_value)
      o.transitive.path_ratio = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--poor-distance") == 0 && has_value)
      o.transitive.poor_distance = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--max-hops") == 0 && has_value)
      o.transitive.max_hops = static_cast<std::size_t>(std::atol(argv[++i]));
    else if (std::strcmp(argv[i], "--bridges") == 0 && has_value)
      o.bridge_neighbours = static_cast<std::size_t>(std::atol(argv[++i]));
    else if (std::strcmp(argv[i], "--inflation") == 0 && has_value)
      o.mcl.inflation = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--fresh") == 0)
      o.fresh = true;
    else if (std::strcmp(argv[i], "--unweighted-links") == 0)
      o.weighted_links = false;
    else {
      std::fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 64;
    }
  }
  return run_quality(o);
}
