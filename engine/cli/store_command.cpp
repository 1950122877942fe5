// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph store info|check|nearest|show RESULTS` — what a result store holds, whether
// it is consistent, each shape's nearest neighbours, and one stored pair's correspondence.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>

#include "core/collection/collection_distance.h"
#include "core/collection/nearest_shapes.h"
#include "core/common/errors.h"
#include "engine/cli/analysis_run.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "engine/cli/store_distances.h"
#include "storage/blend_run_check.h"
#include "storage/labels_io.h"
#include "storage/native_graph.h"
#include "storage/result_schema.h"
#include "storage/run_parameters.h"
#include "storage/store_check.h"
#include "storage/store_info.h"
#include "storage/store_reader.h"
#include "workers/correspondence_parameters.h"

namespace topomorph::engine {
namespace {

struct StoreOptions {
  std::string dir;
  std::size_t k = 3;
  std::vector<std::string> shapes;
  std::string distance = "covered";
  double uncovered_weight = CollectionDistanceOptions{}.uncovered_weight;
  std::string a, b;  ///< store show: the two shapes, in the order asked
};

/// The analysis parameter lines that are not this topomorph's defaults for the same analyses and k.
std::vector<std::string> non_default_analysis_parameters(const storage::AnalysisManifest& a) {
  std::size_t k = 0;
  for (const std::string& line : storage::parameter_lines(a.parameters))
    if (line.starts_with("k_medoids.k=")) k = std::stoul(line.substr(12));
  const auto d = storage::parameter_lines(describe_analysis_parameters(AnalysisRunOptions{}, k, a.analyses));
  std::vector<std::string> out;
  for (const std::string& line : storage::parameter_lines(a.parameters))
    if (std::find(d.begin(), d.end(), line) == d.end()) out.push_back(line);
  return out;
}

/// The store's parameter lines that are not this topomorph's defaults for its method and seed.
std::vector<std::string> non_default_parameters(const storage::AllPairsManifest& m) {
  workers::CorrespondenceParameters defaults;
  defaults.seed = m.seed;
  try {
    defaults.method = workers::parse_match_method(m.method);
  } catch (const InvalidInput&) {
    return storage::parameter_lines(m.parameters);
  }
  const auto d = storage::parameter_lines(workers::describe_parameters(defaults));
  std::vector<std::string> out;
  for (const std::string& line : storage::parameter_lines(m.parameters))
    if (std::find(d.begin(), d.end(), line) == d.end()) out.push_back(line);
  return out;
}

/// The blend runs under RESULTS/blends as `store info` shows them (JSON and text).
nlohmann::json blend_runs_json(const std::vector<storage::BlendRunInfo>& runs) {
  nlohmann::json out = nlohmann::json::array();
  for (const storage::BlendRunInfo& r : runs) {
    nlohmann::json j{{"name", r.name},
                     {"dir", r.dir.string()},
                     {"pair_count", r.pair_count},
                     {"paths_per_pair", r.paths_per_pair},
                     {"inbetweens_per_path", r.inbetweens_per_path},
                     {"seed", r.seed},
                     {"paths_total", r.task_total},
                     {"paths_committed", r.committed},
                     {"batches", r.batches},
                     {"has_blends", r.has_blends},
                     {"complete", r.complete},
                     {"blends_bytes", r.blends_bytes},
                     {"inbetweens_kept", r.kept_inbetweens},
                     {"problem", r.problem},
                     {"pairs", nlohmann::json::array()}};
    for (const storage::BlendPairSummary& p : r.pairs)
      j["pairs"].push_back({{"source", p.source},
                            {"target", p.target},
                            {"paths", p.paths},
                            {"committed", p.committed},
                            {"failed", p.failed},
                            {"kept", p.kept},
                            {"error", p.error}});
    out.push_back(std::move(j));
  }
  return out;
}

std::string blend_runs_text(const std::vector<storage::BlendRunInfo>& runs) {
  if (runs.empty()) return "  blend runs: none (`topomorph blends` makes one)\n";
  std::string out;
  for (const storage::BlendRunInfo& r : runs) {
    out +=
        fmt::format("  blend run {}: {} pairs x {} paths x {} in-betweens, seed {}; {} of {} paths committed in {} batches",
                    r.name, r.pair_count, r.paths_per_pair, r.inbetweens_per_path, r.seed, r.committed, r.task_total, r.batches);
    if (r.has_blends)
      out += fmt::format("; blends.h5 {}, {} in-betweens kept, {:.1f} MB{}\n", r.complete ? "complete" : "partial",
                         r.kept_inbetweens, static_cast<double>(r.blends_bytes) / 1e6,
                         r.problem.empty() ? "" : " (" + r.problem + ")");
    else
      out += fmt::format("; blends.h5 not served: {}\n", r.problem);
    std::size_t failed_pairs = 0;
    for (const storage::BlendPairSummary& p : r.pairs) failed_pairs += p.error.empty() ? 0 : 1;
    if (failed_pairs > 0)
      out += fmt::format("    {} pairs could not be blended (`--json store info` names them)\n", failed_pairs);
  }
  return out;
}

std::vector<storage::BlendRunInfo> read_blend_runs(const std::string& dir) {
  std::vector<storage::BlendRunInfo> runs;
  for (const auto& run : storage::blend_run_dirs(dir)) runs.push_back(storage::read_blend_run_info(run));
  return runs;
}

int run_info(const StoreOptions& o, const GlobalOptions& global) {
  const storage::StoreInfo info = storage::read_store_info(o.dir);
  const std::vector<storage::BlendRunInfo> blend_runs = read_blend_runs(o.dir);
  const auto& m = info.manifest;
  if (global.json) {
    nlohmann::json j{{"store", o.dir},
                     {"schema_version", storage::schema::kVersion},
                     {"collection_fingerprint", info.fingerprint},
                     {"method", m.method},
                     {"seed", m.seed},
                     {"shapes", m.shapes.size()},
                     {"skipped", m.skipped.size()},
                     {"pairs_total", info.pair_total},
                     {"pairs_committed", info.pairs_committed},
                     {"pairs_failed", info.pairs_failed},
                     {"batches", info.batches},
                     {"has_results", info.has_results},
                     {"results_pairs", info.results_pairs},
                     {"complete", info.has_results && info.results_pairs == info.pair_total},
                     {"results_problem", info.results_problem},
                     {"lost_batches", info.lost_batches}};
    // The manifest's canonical "key=value" lines; null for a store made before they were recorded.
    j["parameters"] = m.parameters.empty() ? nlohmann::json(nullptr) : nlohmann::json(storage::parameter_lines(m.parameters));
    if (info.timing)
      j["timing"] = {{"wall_seconds", info.timing->wall_seconds},
                     {"ranks", info.timing->ranks},
                     {"threads_per_rank", info.timing->threads_per_rank}};
    for (const auto& s : m.skipped) j["skipped_files"].push_back({{"path", s.path}, {"reason", s.reason}});
    if (info.analysis) {
      const auto& a = *info.analysis;
      j["analysis"] = {{"analyses", a.analyses},
                       {"distance", a.distance},
                       {"parameters", storage::parameter_lines(a.parameters)},
                       {"source_pairs", a.source_pairs},
                       {"stale", info.analysis_stale},
                       {"categories", a.category_source},
                       {"part_labels", a.has_part_labels},
                       {"topomorph_version", a.tool_version}};
    } else {
      j["analysis"] = nullptr;
    }
    if (!info.analysis_problem.empty()) j["analysis_problem"] = info.analysis_problem;
    j["blend_runs"] = blend_runs_json(blend_runs);
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  const double pct =
      info.pair_total > 0 ? 100.0 * static_cast<double>(info.pairs_committed) / static_cast<double>(info.pair_total) : 100.0;
  std::cout << fmt::format("store {} (schema v{}, topomorph {})\n", o.dir, storage::schema::kVersion, m.tool_version);
  std::cout << fmt::format("  collection: {} shapes, fingerprint {}; method {}, seed {}\n", m.shapes.size(), info.fingerprint,
                           m.method, m.seed);
  if (m.parameters.empty()) {
    std::cout << "  parameters: not recorded (store made before topomorph recorded them; it cannot be resumed)\n";
  } else {
    std::string changed;
    for (const std::string& line : non_default_parameters(m)) changed += " " + line;
    std::cout << (changed.empty() ? std::string("  parameters: this topomorph's defaults\n")
                                  : "  parameters: this topomorph's defaults except" + changed + "\n");
  }
  std::cout << fmt::format("  committed: {} of {} pairs ({:.1f}%) in {} batches; {} failed\n", info.pairs_committed,
                           info.pair_total, pct, info.batches, info.pairs_failed);
  if (info.has_results)
    std::cout << fmt::format("  results.h5: {} pairs{}\n", info.results_pairs,
                             info.results_pairs == info.pair_total        ? " (complete)"
                             : info.results_pairs == info.pairs_committed ? " (partial)"
                                                                          : " (stale: run allpairs --resume to consolidate)");
  else
    std::cout << fmt::format("  results.h5: not served: {} (run allpairs --resume to finish)\n", info.results_problem);
  for (const auto& lost : info.lost_batches)
    std::cout << fmt::format("  damaged batch: {} (allpairs --resume recomputes its pairs)\n", lost);
  if (info.timing)
    std::cout << fmt::format("  last run: {:.2f} s wall on {} rank(s) × {} thread(s)\n", info.timing->wall_seconds,
                             info.timing->ranks, info.timing->threads_per_rank);
  for (const auto& s : m.skipped) std::cout << fmt::format("  skipped: {} ({})\n", s.path, s.reason);
  if (info.analysis) {
    const auto& a = *info.analysis;
    std::string names;
    for (const std::string& x : a.analyses) names += (names.empty() ? "" : ", ") + x;
    std::cout << fmt::format("  analysis: {}; distance {}; from {} pairs{}\n", names, a.distance, a.source_pairs,
                             info.analysis_stale ? " (stale: the store has changed since; rerun `topomorph analyze`)" : "");
    std::string changed;
    for (const std::string& line : non_default_analysis_parameters(a)) changed += " " + line;
    std::string k;
    for (const std::string& line : storage::parameter_lines(a.parameters))
      if (line.starts_with("k_medoids.k=")) k = line.substr(12);
    std::cout << (changed.empty()
                      ? fmt::format("    parameters: this topomorph's defaults (k-medoids k = {})\n", k)
                      : fmt::format("    parameters: this topomorph's defaults (k-medoids k = {}) except{}\n", k, changed));
  } else if (!info.analysis_problem.empty()) {
    std::cout << fmt::format("  analysis: not served: {}\n", info.analysis_problem);
  } else {
    std::cout << "  analysis: none (`topomorph analyze` computes it)\n";
  }
  std::cout << blend_runs_text(blend_runs);
  return 0;
}

int run_check(const StoreOptions& o, const GlobalOptions& global) {
  storage::StoreCheck check = storage::check_store(o.dir);
  nlohmann::json blend_json = nlohmann::json::array();
  std::string blend_text;
  for (const auto& run : storage::blend_run_dirs(o.dir)) {
    const storage::BlendRunCheck b = storage::check_blend_run(run);
    check.problems.insert(check.problems.end(), b.problems.begin(), b.problems.end());
    blend_json.push_back({{"name", run.filename().string()},
                          {"ok", b.problems.empty()},
                          {"paths_checked", b.paths_checked},
                          {"batches_checked", b.batches_checked}});
    blend_text += fmt::format("blend run {}: {} ({} paths in {} batches checked)\n", run.filename().string(),
                              b.problems.empty() ? "consistent" : "INCONSISTENT", b.paths_checked, b.batches_checked);
  }
  if (global.json) {
    std::cout << nlohmann::json{{"store", o.dir},
                                {"ok", check.problems.empty()},
                                {"problems", check.problems},
                                {"notes", check.notes},
                                {"pairs_checked", check.pairs_checked},
                                {"batches_checked", check.batches_checked},
                                {"analysis_checked", check.analysis_checked},
                                {"blend_runs", blend_json}}
                     .dump(2)
              << "\n";
  } else {
    for (const auto& p : check.problems) std::cout << "problem: " << p << "\n";
    for (const auto& n : check.notes) std::cout << "note: " << n << "\n";
    std::cout << fmt::format("{}: {} ({} pairs in {} batches checked{})\n", o.dir,
                             check.problems.empty() ? "consistent" : "INCONSISTENT", check.pairs_checked, check.batches_checked,
                             check.analysis_checked ? ", and the analysis" : "");
    std::cout << blend_text;
  }
  return check.problems.empty() ? 0 : 1;
}

int run_nearest(const StoreOptions& o, const GlobalOptions& global) {
  const auto reader = storage::StoreReader::open(o.dir);
  const auto& shapes = reader->manifest().shapes;
  std::vector<std::uint32_t> which;
  for (const std::string& name : o.shapes) which.push_back(reader->shape_id(name));
  if (which.empty())
    for (std::uint32_t i = 0; i < reader->shape_count(); ++i) which.push_back(i);
  // energy is the store's own distance; the others are computed from each pair's stored energies
  // and correspondence (the same values `topomorph analyze` stores).
  const CollectionDistanceOptions distance{.kind = *parse_collection_distance(o.distance),
                                           .uncovered_weight = o.uncovered_weight};
  std::optional<StoreDistances> inputs;
  if (distance.kind != CollectionDistance::Energy) inputs.emplace(reader->manifest(), CoverageRule::Balanced);
  nlohmann::json out = nlohmann::json::array();
  for (std::uint32_t i : which) {
    const auto nearest = nearest_shapes(inputs ? inputs->row(*reader, i, distance) : reader->distance_row(i), i, o.k);
    if (global.json) {
      nlohmann::json row{{"shape", shapes[i].name}, {"nearest", nlohmann::json::array()}};
      for (const Neighbour& nb : nearest) row["nearest"].push_back({{"shape", shapes[nb.shape].name}, {"distance", nb.distance}});
      out.push_back(row);
    } else {
      std::string line = fmt::format("{:<24}", shapes[i].name);
      for (const Neighbour& nb : nearest) line += fmt::format("  {} ({:.4f})", shapes[nb.shape].name, nb.distance);
      std::cout << line << "\n";
    }
  }
  if (global.json) std::cout << out.dump(2) << "\n";
  return 0;
}

/// One shape of a stored pair as `store show` names its parts: the id from the store's own graph
/// text and, when a `.labels` file sits beside the shape file it was read from, the label.
struct NamedShape {
  std::string name;
  StructureGraph graph;
  std::optional<PartLabels> labels;
  std::string labels_note;  ///< why labels are absent ("" when present)

  [[nodiscard]] nlohmann::ordered_json part_json(std::uint32_t p) const {
    nlohmann::ordered_json j{{"part", graph.parts[PartId(p)].name}};
    if (labels) j["label"] = (*labels)[PartId(p)];
    return j;
  }
  [[nodiscard]] std::string part_text(std::uint32_t p) const {
    return labels ? fmt::format("{} ({})", graph.parts[PartId(p)].name, (*labels)[PartId(p)]) : graph.parts[PartId(p)].name;
  }
};

NamedShape named_shape(const storage::StoreShape& shape) {
  NamedShape out{
      shape.name, storage::parse_native_graph(shape.graph_json, shape.name + " (graph stored in the manifest)"), {}, {}};
  const auto labels = storage::labels_path_for(shape.source_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(labels, ec)) {
    out.labels_note = "no " + labels.string();
    return out;
  }
  try {
    out.labels = storage::read_labels(labels, out.graph);
  } catch (const Error& e) {
    out.labels_note = e.what();  // a stale or broken labels file: shown as such, ids still printed
  }
  return out;
}

const char* origin_name(std::uint8_t origin) {
  switch (origin) {
    case 0:
      return "search";
    case 1:
      return "coverage";
    case 2:
      return "expansion";
    case 3:
      return "given";
    default:
      return "?";
  }
}
const char* split_name(std::uint8_t split) { return split == 1 ? "clone" : split == 2 ? "cut" : "-"; }

/// One match of the pair as shown: its parts on each side (first-seen order) and the Cut pieces.
struct ShownMatch {
  std::uint8_t origin = 0, split = 0;
  std::vector<std::uint32_t> left, right;  ///< parts of the first / second shape asked for
  std::map<std::uint32_t, std::uint16_t> left_piece, right_piece;
};

int run_show(const StoreOptions& o, const GlobalOptions& global) {
  const auto reader = storage::StoreReader::open(o.dir);
  const std::uint32_t a = reader->shape_id(o.a), b = reader->shape_id(o.b);
  if (a == b) throw InvalidInput("store show: " + o.a + " twice; a pair has two different shapes");
  const auto record = reader->pair(a, b);
  if (!record)
    throw NotFound(
        fmt::format("{}: pair {} – {} is not in the store yet ({} of {} pairs committed; allpairs --resume computes the rest)",
                    o.dir, o.a, o.b, reader->pairs_committed(), reader->pair_total()));
  // Stored as (i, j) with i < j; shown in the order asked: left = a.
  const bool flipped = record->source != a;
  const auto& shapes = reader->manifest().shapes;
  const NamedShape left = named_shape(shapes[a]), right = named_shape(shapes[b]);
  // Searches: energy_forward maps record.source onto record.target.
  const double a_to_b = flipped ? record->energy_backward : record->energy_forward;
  const double b_to_a = flipped ? record->energy_forward : record->energy_backward;
  const bool won_b_to_a = record->reversed != flipped;

  std::vector<ShownMatch> matches;
  std::map<std::uint32_t, std::size_t> by_index;
  for (const auto& row : record->part_pairs) {
    auto [it, fresh] = by_index.emplace(row.match, matches.size());
    if (fresh) matches.push_back({row.origin, row.split, {}, {}, {}, {}});
    ShownMatch& m = matches[it->second];
    const std::uint32_t l = flipped ? row.target_part : row.source_part;
    const std::uint32_t r = flipped ? row.source_part : row.target_part;
    const auto add = [](std::vector<std::uint32_t>& side, std::uint32_t part) {
      if (part != storage::schema::kNoPart && std::find(side.begin(), side.end(), part) == side.end()) side.push_back(part);
    };
    add(m.left, l);
    add(m.right, r);
    if (row.piece != storage::schema::kNoPiece) {
      // The piece belongs to the part of the many side (the side with more than one part).
      m.left_piece[l] = row.piece;
      m.right_piece[r] = row.piece;
    }
  }
  std::vector<std::uint32_t> unmatched_left, unmatched_right;
  for (const auto& u : record->unmatched) ((u.side == 0) != flipped ? unmatched_left : unmatched_right).push_back(u.part);
  const auto kind_of = [](const ShownMatch& m) { return fmt::format("{}→{}", m.left.size(), m.right.size()); };

  if (global.json) {
    nlohmann::ordered_json j{{"store", o.dir}, {"source", o.a}, {"target", o.b}, {"ok", record->ok}};
    if (!record->ok) {
      j["error"] = record->error;
      std::cout << j.dump(2) << "\n";
      return kExitOk;
    }
    j["energy"] = record->energy;
    j["energy_source_to_target"] = a_to_b;
    j["energy_target_to_source"] = b_to_a;
    j["winning_search"] = won_b_to_a ? "target_to_source" : "source_to_target";
    j["energy_terms"] = {{"deformation", record->deformation}, {"connectivity", record->connectivity}, {"split", record->split}};
    j["labels"] = {{"source", left.labels ? nlohmann::ordered_json(true) : nlohmann::ordered_json(left.labels_note)},
                   {"target", right.labels ? nlohmann::ordered_json(true) : nlohmann::ordered_json(right.labels_note)}};
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const ShownMatch& m : matches) {
      nlohmann::ordered_json jm{{"kind", kind_of(m)}, {"provenance", origin_name(m.origin)}, {"split", split_name(m.split)}};
      const auto side = [&](const NamedShape& shape, const std::vector<std::uint32_t>& parts,
                            const std::map<std::uint32_t, std::uint16_t>& pieces, bool many) {
        nlohmann::ordered_json out = nlohmann::ordered_json::array();
        for (std::uint32_t p : parts) {
          auto jp = shape.part_json(p);
          if (many && pieces.count(p)) jp["piece"] = pieces.at(p);
          out.push_back(jp);
        }
        return out;
      };
      jm["source"] = side(left, m.left, m.left_piece, m.left.size() > 1);
      jm["target"] = side(right, m.right, m.right_piece, m.right.size() > 1);
      list.push_back(jm);
    }
    j["matches"] = list;
    j["unmatched_source"] = nlohmann::ordered_json::array();
    for (std::uint32_t p : unmatched_left) j["unmatched_source"].push_back(left.part_json(p));
    j["unmatched_target"] = nlohmann::ordered_json::array();
    for (std::uint32_t p : unmatched_right) j["unmatched_target"].push_back(right.part_json(p));
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("{} → {} in {} (method {})\n", o.a, o.b, o.dir, reader->manifest().method);
  if (!record->ok) {
    std::cout << "failed: " << record->error << "\n";
    return kExitOk;
  }
  std::cout << fmt::format(
      "energy {:.4f}: search {} → {} {:.4f}, {} → {} {:.4f} (winner: {}); terms Ed {:.4f}, Ec {:.4f}, Es {:.4f}\n",
      record->energy, o.a, o.b, a_to_b, o.b, o.a, b_to_a, won_b_to_a ? o.b + " → " + o.a : o.a + " → " + o.b, record->deformation,
      record->connectivity, record->split);
  for (const NamedShape* shape : {&left, &right})
    if (!shape->labels) std::cout << fmt::format("labels of {}: none ({})\n", shape->name, shape->labels_note);
  std::cout << fmt::format("\n{} matches:\n  {:<5} {:<10} {:<6} {:<36} {}\n", matches.size(), "kind", "provenance", "split", o.a,
                           o.b);
  const auto parts = [](const NamedShape& shape, const std::vector<std::uint32_t>& list,
                        const std::map<std::uint32_t, std::uint16_t>& pieces) {
    std::string out;
    for (std::uint32_t p : list) {
      out += (out.empty() ? "" : ", ") + shape.part_text(p);
      if (list.size() > 1 && pieces.count(p)) out += fmt::format(" [piece {}]", pieces.at(p));
    }
    return out.empty() ? std::string("-") : out;
  };
  for (const ShownMatch& m : matches)
    std::cout << fmt::format("  {:<5} {:<10} {:<6} {:<36} {}\n", kind_of(m), origin_name(m.origin), split_name(m.split),
                             parts(left, m.left, m.left_piece), parts(right, m.right, m.right_piece));
  std::cout << "\nunmatched " << o.a << ": " << parts(left, unmatched_left, {}) << "\nunmatched " << o.b << ": "
            << parts(right, unmatched_right, {}) << "\n";
  return kExitOk;
}

}  // namespace

void add_store_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  CLI::App* store = app.add_subcommand("store", "Inspect an all-pairs result store");
  store->require_subcommand(1);
  auto o = std::make_shared<StoreOptions>();

  CLI::App* info = store->add_subcommand("info", "What a store holds and how complete it is");
  info->add_option("results", o->dir, "Result store folder (allpairs --out)")->required();
  info->footer(examples({"topomorph store info chairs.results", "topomorph --json store info chairs.results"}));
  info->callback([o, &global, &action] { action = [o, &global] { return run_info(*o, global); }; });

  CLI::App* check = store->add_subcommand("check", "Verify a store: exit 0 consistent, 1 problems found (each printed)");
  check->add_option("results", o->dir, "Result store folder")->required();
  check->footer(examples({"topomorph store check chairs.results"}));
  check->callback([o, &global, &action] { action = [o, &global] { return run_check(*o, global); }; });

  CLI::App* nearest = store->add_subcommand("nearest", "Each shape's nearest neighbours by a collection distance");
  nearest->add_option("results", o->dir, "Result store folder")->required();
  nearest->add_option("shapes", o->shapes, "Shape names (default: every shape)");
  nearest->add_option("-k", o->k, "Neighbours per shape")->check(count_in(1, 1000000));
  nearest
      ->add_option(
          "--distance", o->distance,
          "covered (mean directed energy + λ × mean uncovered share), mean-energy, or energy (the thesis' stored distance)")
      ->check(CLI::IsMember({"energy", "mean-energy", "covered"}))
      ->capture_default_str();
  nearest->add_option("--uncovered-weight", o->uncovered_weight, "λ of the covered distance")
      ->check(finite_in(0, 1000))
      ->capture_default_str();
  nearest->footer(examples({"topomorph store nearest chairs.results chair_001 -k 5",
                            "topomorph store nearest chairs.results chair_001 --distance energy"}));
  nearest->callback([o, &global, &action] { action = [o, &global] { return run_nearest(*o, global); }; });

  CLI::App* show = store->add_subcommand(
      "show",
      "One stored pair: its matches (kind, provenance, split and pieces), unmatched parts, energies; part labels "
      "when .labels files sit beside the shape files");
  show->add_option("results", o->dir, "Result store folder")->required();
  show->add_option("source", o->a, "The first shape's name (its parts in the left column)")->required();
  show->add_option("target", o->b, "The second shape's name")->required();
  show->footer(examples({"topomorph store show chairs.results chair_000 chair_001",
                         "topomorph --json store show chairs.results chair_001 chair_000"}));
  show->callback([o, &global, &action] { action = [o, &global] { return run_show(*o, global); }; });
}

}  // namespace topomorph::engine
