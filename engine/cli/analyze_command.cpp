// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph analyze RESULTS` — the collection analyses of a result store (issue 12:
// medoids, shape clusters, part classes, the exploration map, transitive correspondences), written
// into RESULTS/analysis/ and summarised on stdout.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/cli/analysis_run.h"
#include "engine/cli/command.h"
#include "storage/analysis_store.h"
#include "storage/result_schema.h"
#include "storage/run_parameters.h"

namespace topomorph::engine {
namespace {

namespace schema = storage::schema;
using nlohmann::json;

struct AnalyzeFlags {
  AnalysisRunOptions run;
  std::string distance = "covered";
  std::string coverage = "balanced";
  std::string part_sets = "auto";
  bool medoids = false, clusters = false, parts = false, embedding = false, transitive = false;
  bool uniform_links = false;
};

std::string text_of(const char* chars, std::size_t size) { return {chars, strnlen(chars, size)}; }

/// The summary of a published analysis, read back from the file (what a reader of the store sees).
json summary_json(const storage::AnalysisReader& a, const AnalysisRunSummary& run) {
  const storage::AnalysisManifest& m = a.manifest();
  const auto& names = a.shapes().names;
  const auto& categories = a.shapes().category_names;
  const auto category = [&](std::uint32_t c) { return c == schema::kNoCategory ? std::string("all") : categories.at(c); };
  json j;
  j["store"] = run.file.parent_path().parent_path().string();
  j["file"] = run.file.string();
  j["file_bytes"] = run.file_bytes;
  j["analyses"] = m.analyses;
  j["distance"] = m.distance;
  j["parameters"] = storage::parameter_lines(m.parameters);
  j["shapes"] = m.shape_count;
  j["pairs"] = {{"total", m.pair_total}, {"read", m.source_pairs}, {"complete", m.source_pairs == m.pair_total}};
  j["categories"] = {{"source", m.category_source}, {"names", categories}};
  j["part_labels"] = m.has_part_labels ? json("read") : json(run.labels_problem);
  j["ranking"] = json::array();
  for (const auto& r : a.retrieval())
    j["ranking"].push_back({{"distance", text_of(r.distance, sizeof r.distance)},
                            {"category", category(r.category)},
                            {"queries", r.queries},
                            {"nearest_accuracy", r.nearest_accuracy},
                            {fmt::format("precision_at_{}", a.retrieval_k()), r.precision_at_k}});
  if (m.has(schema::kAnalysisMedoids)) {
    json sets = json::array();
    for (const auto& r : a.medoids()) {
      const char* kind = r.set == static_cast<std::uint8_t>(schema::MedoidSet::All)        ? "all"
                         : r.set == static_cast<std::uint8_t>(schema::MedoidSet::Category) ? "category"
                                                                                           : "cluster";
      json row{{"set", kind},
               {"medoid", names.at(r.shape)},
               {"members", r.members},
               {"distance_sum", r.distance_sum},
               {"mean_distance", r.members > 1 ? r.distance_sum / (r.members - 1) : 0.0}};
      if (r.set == static_cast<std::uint8_t>(schema::MedoidSet::Category)) row["category"] = categories.at(r.group);
      if (r.set == static_cast<std::uint8_t>(schema::MedoidSet::Cluster)) row["cluster"] = r.group;
      sets.push_back(row);
    }
    j["medoids"] = sets;
    const auto& k = a.k_medoids();
    json medoids = json::array();
    for (std::uint32_t s : k.medoids) medoids.push_back(names.at(s));
    j["k_medoids"] = {{"k", k.medoids.size()},      {"medoids", medoids}, {"cost", k.cost},
                      {"build_cost", k.build_cost}, {"swaps", k.swaps},   {"converged", k.converged}};
  }
  if (m.has(schema::kAnalysisClusters))
    j["clusters"] = {{"count", a.clusters().count}, {"silhouette", a.clusters().silhouette}, {"cut", a.clusters().cut}};
  if (m.has(schema::kAnalysisEmbedding)) {
    const auto& e = a.embedding();
    j["embedding"] = {{"stress", e.stress},
                      {"eigenvalues", {e.eigenvalue_1, e.eigenvalue_2}},
                      {"converged", e.converged},
                      {"delaunay_edges", e.delaunay_edges},
                      {"edges_kept", e.edges.size()},
                      {"edge_threshold", std::isfinite(e.edge_threshold) ? json(e.edge_threshold) : json("inf")}};
  }
  if (m.has(schema::kAnalysisParts)) {
    json sets = json::array();
    std::uint64_t classes = 0;
    for (const auto& s : a.parts().sets) {
      sets.push_back({{"set", category(s.category)},
                      {"shapes", s.shapes},
                      {"pairs", s.pairs},
                      {"links", s.links},
                      {"classes", s.classes},
                      {"iterations", s.iterations},
                      {"converged", s.converged != 0}});
      classes += s.classes;
    }
    json scores = json::array();
    for (const auto& s : a.parts().scores)
      scores.push_back({{"category", category(s.category) == "all" ? "mean" : category(s.category)},
                        {"pairs", s.pairs},
                        {"coarse_precision", s.precision},
                        {"coarse_recall", s.recall}});
    j["part_classes"] = {{"classes", classes}, {"sets", sets}, {"scores", scores}};
  }
  if (m.has(schema::kAnalysisTransitive)) {
    const auto& t = a.transitive_summary();
    json scores = json::array();
    for (const auto& s : a.transitive_scores())
      scores.push_back(
          {{"category", category(s.category)},
           {"pairs", s.pairs},
           {"chosen", s.chosen},
           {"better", s.better},
           {"worse", s.worse},
           {"chosen_direct", {{"precision", s.chosen_direct_precision}, {"recall", s.chosen_direct_recall}}},
           {"chosen_transitive", {{"precision", s.chosen_transitive_precision}, {"recall", s.chosen_transitive_recall}}},
           {"all_direct", {{"precision", s.all_direct_precision}, {"recall", s.all_direct_recall}}},
           {"all_with_rule", {{"precision", s.all_chosen_precision}, {"recall", s.all_chosen_recall}}}});
    j["transitive"] = {{"pairs_considered", t.pairs_considered},
                       {"pairs_with_bridge", t.pairs_with_bridge},
                       {"pairs_chosen", t.pairs_chosen},
                       {"scores", scores}};
  }
  j["seconds"] = json::object();
  for (const auto& [step, s] : run.seconds) j["seconds"][step] = s;
  return j;
}

void print_summary(const storage::AnalysisReader& a, const AnalysisRunSummary& run) {
  const storage::AnalysisManifest& m = a.manifest();
  const auto& names = a.shapes().names;
  const auto& categories = a.shapes().category_names;
  const auto category = [&](std::uint32_t c) { return c == schema::kNoCategory ? std::string("all") : categories.at(c); };
  std::cout << fmt::format("analysis of {} ({} shapes, {} of {} pairs, method {}): distance {}\n",
                           run.file.parent_path().parent_path().string(), m.shape_count, m.source_pairs, m.pair_total, m.method,
                           m.distance);
  std::cout << fmt::format("  categories: {} ({}); part labels: {}\n",
                           categories.empty() ? "none" : fmt::format("{}", categories.size()), m.category_source,
                           m.has_part_labels ? "read" : "not used (" + run.labels_problem + ")");
  if (!a.retrieval().empty()) {
    std::cout << fmt::format("  ranking, nearest-neighbour category accuracy / precision at {}:\n", a.retrieval_k());
    std::string header = fmt::format("    {:<12}", "distance");
    for (const std::string& c : categories) header += fmt::format(" {:>13}", c);
    std::cout << header << fmt::format(" {:>13}\n", "all");
    std::string line, current;
    for (const auto& r : a.retrieval()) {
      const std::string d = text_of(r.distance, sizeof r.distance);
      if (d != current) {
        if (!line.empty()) std::cout << line << "\n";
        current = d;
        line = fmt::format("    {:<12}", d + (d == m.distance ? "*" : ""));
      }
      line += fmt::format(" {:>13}", fmt::format("{:.3f} / {:.3f}", r.nearest_accuracy, r.precision_at_k));
    }
    std::cout << line << "\n";
  }
  if (m.has(schema::kAnalysisMedoids)) {
    for (const auto& r : a.medoids()) {
      const double mean = r.members > 1 ? r.distance_sum / (r.members - 1) : 0.0;
      if (r.set == static_cast<std::uint8_t>(schema::MedoidSet::All))
        std::cout << fmt::format("  medoid of the collection: {} (mean distance to the other {}: {:.4f})\n", names.at(r.shape),
                                 r.members - 1, mean);
      else if (r.set == static_cast<std::uint8_t>(schema::MedoidSet::Category))
        std::cout << fmt::format("  medoid of {:<11} {} (mean distance to the other {}: {:.4f})\n", category(r.group) + ":",
                                 names.at(r.shape), r.members - 1, mean);
    }
    const auto& k = a.k_medoids();
    std::string medoids;
    for (std::uint32_t s : k.medoids) medoids += " " + names.at(s);
    std::cout << fmt::format("  {}-medoids (PAM BUILD + FastPAM1 SWAP, {} swaps, cost {:.4f} -> {:.4f}):{}\n", k.medoids.size(),
                             k.swaps, k.build_cost, k.cost, medoids);
  }
  if (m.has(schema::kAnalysisClusters)) {
    std::string per_cluster;
    for (const auto& r : a.medoids())
      if (r.set == static_cast<std::uint8_t>(schema::MedoidSet::Cluster))
        per_cluster += fmt::format(" {}({})", names.at(r.shape), r.members);
    std::cout << fmt::format("  shape clusters (average linkage, {} cut): {}, mean silhouette {:.3f}{}\n", a.clusters().cut,
                             a.clusters().count, a.clusters().silhouette, per_cluster.empty() ? "" : "; medoids:" + per_cluster);
  }
  if (m.has(schema::kAnalysisEmbedding)) {
    const auto& e = a.embedding();
    std::cout << fmt::format(
        "  exploration map (classical MDS): Kruskal stress-1 {:.3f}, eigenvalues {:.4f} {:.4f}{}; {} of {} "
        "Delaunay edges kept at d <= {:.4f}\n",
        e.stress, e.eigenvalue_1, e.eigenvalue_2, e.converged ? "" : " (NOT converged)", e.edges.size(), e.delaunay_edges,
        e.edge_threshold);
  }
  if (m.has(schema::kAnalysisParts)) {
    std::string sets;
    std::uint64_t classes = 0;
    for (const auto& s : a.parts().sets) {
      sets += fmt::format(" {} {}", category(s.category), s.classes);
      classes += s.classes;
    }
    std::cout << fmt::format("  part classes (Markov clustering): {} in {} set(s):{}\n", classes, a.parts().sets.size(), sets);
    if (!a.parts().scores.empty()) {
      std::string line = "    coarse precision / recall (Table 3.2):";
      for (const auto& s : a.parts().scores)
        line += fmt::format(" {} {:.3f} / {:.3f};", s.category == schema::kNoCategory ? "mean" : category(s.category),
                            s.precision, s.recall);
      line.pop_back();
      std::cout << line << "\n";
    }
  }
  if (m.has(schema::kAnalysisTransitive)) {
    const auto& t = a.transitive_summary();
    std::cout << fmt::format("  transitive correspondences: {} pairs, {} with a bridge, {} chosen (≤ {} hops over {} nearest)\n",
                             t.pairs_considered, t.pairs_with_bridge, t.pairs_chosen, t.max_hops, t.bridges);
    for (const auto& s : a.transitive_scores())
      if (s.category == schema::kNoCategory)
        std::cout << fmt::format(
            "    same-category pairs: {}, chosen {}: fine P / R direct {:.3f} / {:.3f} -> transitive {:.3f} / {:.3f} ({} better, "
            "{} worse); over all of them direct {:.3f} / {:.3f}, with the rule {:.3f} / {:.3f}\n",
            s.pairs, s.chosen, s.chosen_direct_precision, s.chosen_direct_recall, s.chosen_transitive_precision,
            s.chosen_transitive_recall, s.better, s.worse, s.all_direct_precision, s.all_direct_recall, s.all_chosen_precision,
            s.all_chosen_recall);
  }
  double total = 0;
  for (const auto& [step, s] : run.seconds) total += s;
  std::cout << fmt::format("  written: {} ({} bytes) in {:.2f} s\n", run.file.string(), run.file_bytes, total);
}

int run_analyze(AnalyzeFlags flags, const GlobalOptions& global) {
  AnalysisRunOptions& o = flags.run;
  o.distance.kind = *parse_collection_distance(flags.distance);  // CLI::IsMember checked the name
  o.coverage = flags.coverage == "parts" ? CoverageRule::UnmatchedParts : CoverageRule::Balanced;
  o.part_sets = flags.part_sets == "category" ? PartSets::Category : flags.part_sets == "all" ? PartSets::All : PartSets::Auto;
  o.similarity_links = !flags.uniform_links;
  o.quiet = global.log_level == "off" || global.log_level == "error" || global.log_level == "critical";
  if (flags.medoids) o.analyses.push_back(schema::kAnalysisMedoids);
  if (flags.clusters) o.analyses.push_back(schema::kAnalysisClusters);
  if (flags.parts) o.analyses.push_back(schema::kAnalysisParts);
  if (flags.embedding) o.analyses.push_back(schema::kAnalysisEmbedding);
  if (flags.transitive) o.analyses.push_back(schema::kAnalysisTransitive);
  const AnalysisRunSummary run = run_analysis(o);
  const auto reader = storage::AnalysisReader::open(o.results);
  if (global.json)
    std::cout << summary_json(*reader, run).dump(2) << "\n";
  else
    print_summary(*reader, run);
  return 0;
}

}  // namespace

void add_analyze_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto f = std::make_shared<AnalyzeFlags>();
  CLI::App* cmd =
      app.add_subcommand("analyze",
                         "Collection analyses of a result store (medoids, clusters, part classes, exploration map, transitive "
                         "correspondences) into RESULTS/analysis/");
  cmd->add_option("results", f->run.results, "Result store folder (allpairs --out)")->required();
  cmd->add_flag("--medoids", f->medoids,
                "Medoids of the set, of each category and shape cluster, and k-medoids (with --clusters)");
  cmd->add_flag("--clusters", f->clusters, "Shape clusters (average linkage, cut at the best mean silhouette)");
  cmd->add_flag("--parts", f->parts, "Part classes by co-analysis (Markov clustering of the part graph)");
  cmd->add_flag("--embedding", f->embedding, "Exploration map: classical MDS, stress, Delaunay edges below a threshold");
  cmd->add_flag("--transitive", f->transitive, "Transitive correspondences through bridge shapes");
  cmd->add_option("--distance", f->distance, "Collection distance every analysis uses (energy = the thesis' stored distance)")
      ->check(CLI::IsMember({"energy", "mean-energy", "covered"}))
      ->capture_default_str();
  cmd->add_option("--uncovered-weight", f->run.distance.uncovered_weight, "λ of the covered distance")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--coverage", f->coverage, "How uncovered structure is counted: balanced (sample for sample) or parts")
      ->check(CLI::IsMember({"balanced", "parts"}))
      ->capture_default_str();
  cmd->add_option("-k", f->run.k, "k of k-medoids (0 = the number of categories, or round(sqrt(n/2)) without them)");
  cmd->add_option("--cluster-count", f->run.cluster_count, "Shape clusters wanted (0 = cut at the best mean silhouette)");
  cmd->add_option("--max-clusters", f->run.max_clusters, "Largest cluster count the silhouette cut tries")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  cmd->add_option("--part-sets", f->part_sets,
                  "Shapes whose parts are clustered together: auto (per category when known), category, all")
      ->check(CLI::IsMember({"auto", "category", "all"}))
      ->capture_default_str();
  cmd->add_option("--inflation", f->run.mcl.inflation, "Markov clustering inflation (> 1; larger = finer part classes)")
      ->check(CLI::Range(1.0001, 100.0))
      ->capture_default_str();
  cmd->add_option("--links-per-part", f->run.part_graph.links_per_part, "Strongest links kept per part in the part graph")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_flag("--uniform-links", f->uniform_links, "Every pair's part links weigh 1 (default: the pair's similarity)");
  cmd->add_option("--edge-quantile", f->run.edge_quantile,
                  "Exploration map: keep Delaunay edges up to this quantile of their distances")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--max-edge-distance", f->run.max_edge_distance, "Exploration map: and at most this distance")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--bridges", f->run.bridges, "Nearest shapes per shape a bridge path may step to")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--max-hops", f->run.transitive.max_hops, "Longest bridge path (hops)")
      ->check(CLI::Range(2, 255))
      ->capture_default_str();
  cmd->add_option("--path-ratio", f->run.transitive.path_ratio,
                  "Choose the bridge when its summed distance < this × the direct distance")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--poor-distance", f->run.transitive.poor_distance, "Only pairs at least this far apart take a bridge")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--retrieval-k", f->run.retrieval_k, "k of the ranking's precision at k")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->footer(examples({"topomorph analyze bench.results", "topomorph analyze bench.results --medoids --distance energy",
                        "topomorph --json analyze bench.results --transitive --max-hops 4"}));
  cmd->callback([f, &global, &action] { action = [f, &global] { return run_analyze(*f, global); }; });
}

}  // namespace topomorph::engine
