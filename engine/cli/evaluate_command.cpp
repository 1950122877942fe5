// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph evaluate` — precision and recall of predicted part correspondences against
// ground truth (thesis §3.6.2), per category like the thesis' Table 3.3, or for one pair against a
// reference correspondence.txt.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "engine/cli/command.h"
#include "engine/cli/correspondence_runs.h"
#include "engine/cli/exit_codes.h"
#include "engine/cli/geotopo_flags.h"
#include "storage/correspondence_txt.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

using nlohmann::ordered_json;

struct EvaluateOptions {
  std::vector<std::string> inputs;   ///< PREDDIRs (collection mode) or prediction files (pair mode)
  std::vector<std::string> methods;  ///< matchers run in memory
  std::string collection;
  std::string source, target, truth;  ///< pair mode
  std::size_t threads = 0;
  GeoTopoOptions geotopo;  ///< the GeoTopo flags, for every GeoTopo method (geotopo, geotopo-nosym)
};

/// One method's scores: where they came from and the table.
struct MethodTable {
  std::string method;
  std::string from;  ///< the prediction folder, or "computed" for an in-memory run
  EvaluationTable table;
};

bool needs_meshes(const EvaluateOptions& o) {
  return std::any_of(o.methods.begin(), o.methods.end(), [&o](const std::string& m) {
    return method_parameters(m, o.geotopo).method == workers::MatchMethod::GeoTopo;
  });
}

MethodTable score_folder(const std::filesystem::path& dir, const std::vector<storage::LabelledShape>& shapes,
                         const std::vector<workers::CorrespondenceTask>& tasks) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw MissingInput(dir.string() + ": no such prediction folder");
  MethodTable out{.method = {}, .from = dir.string(), .table = {}};
  std::vector<ScoredPair> scored;
  for (const auto& task : tasks) {
    const auto& s = shapes[task.source.index()];
    const auto& t = shapes[task.target.index()];
    const auto path = prediction_path(dir, s, t);
    const auto doc = storage::read_correspondence_json(path);
    if (out.method.empty()) out.method = doc.method;
    if (doc.method != out.method)
      throw FormatError(path.string() + ": method: is '" + doc.method + "', other predictions in " + dir.string() + " are '" +
                        out.method + "'");
    const auto predicted = storage::resolve_pairs(doc, s.graph, t.graph, path.string());
    scored.push_back(score(s, t, doc.error ? std::vector<PartPair>{} : predicted, doc.error.has_value()));
  }
  out.table = tabulate(scored);
  return out;
}

MethodTable score_method(const std::string& method, const std::vector<storage::LabelledShape>& shapes,
                         const std::vector<workers::CorrespondenceTask>& tasks, const EvaluateOptions& o) {
  const workers::CorrespondenceParameters parameters = method_parameters(method, o.geotopo);
  spdlog::info("evaluate: running {} on {} ordered pairs", method, tasks.size());
  const auto records = run_tasks(shapes, tasks, parameters, o.threads);
  std::vector<ScoredPair> scored;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const auto& s = shapes[tasks[k].source.index()];
    const auto& t = shapes[tasks[k].target.index()];
    if (!records[k].ok) spdlog::warn("{}", records[k].error);
    scored.push_back(score(s, t, records[k].ok ? records[k].correspondence.pairs() : std::vector<PartPair>{}, !records[k].ok));
  }
  return {.method = method, .from = "computed", .table = tabulate(scored)};
}

ordered_json row_json(const CategoryScore& row) {
  return {{"category", row.category},
          {"pairs", row.pairs},
          {"failed", row.failed},
          {"fine", {{"precision", row.fine.precision}, {"recall", row.fine.recall}}},
          {"coarse", {{"precision", row.coarse.precision}, {"recall", row.coarse.recall}}}};
}

void print_tables(const std::vector<MethodTable>& tables, const std::string& collection) {
  std::cout << fmt::format("precision (P) and recall (R) over all ordered pairs within each category of {}\n", collection);
  std::cout << fmt::format("fine: labels as deep as both shapes share; coarse: first label component only\n\n");
  std::string head1 = fmt::format("{:<12} {:>6}", "", ""), head2 = fmt::format("{:<12} {:>6}", "category", "pairs");
  for (const auto& m : tables) {
    const std::string title =
        m.from == "computed" ? m.method : m.method + " (" + std::filesystem::path(m.from).filename().string() + ")";
    head1 += fmt::format("  {:^35}", title);
    head2 += fmt::format("  {:>8} {:>8} {:>8} {:>8}", "fine P", "fine R", "coarse P", "coarse R");
  }
  head1.erase(head1.find_last_not_of(' ') + 1);
  std::cout << head1 << "\n" << head2 << "\n";
  const auto line = [&](std::size_t r) {
    const CategoryScore& first =
        r < tables.front().table.categories.size() ? tables.front().table.categories[r] : tables.front().table.mean;
    std::string text = fmt::format("{:<12} {:>6}", first.category, first.pairs);
    for (const auto& m : tables) {
      const CategoryScore& row = r < m.table.categories.size() ? m.table.categories[r] : m.table.mean;
      text += fmt::format("  {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f}", row.fine.precision, row.fine.recall, row.coarse.precision,
                          row.coarse.recall);
    }
    std::cout << text << "\n";
  };
  for (std::size_t r = 0; r < tables.front().table.categories.size(); ++r) line(r);
  line(tables.front().table.categories.size());
  for (const auto& m : tables)
    if (m.table.mean.failed > 0)
      std::cout << fmt::format("\n{} ({}): {} of {} pairs failed and score as empty predictions\n", m.method, m.from,
                               m.table.mean.failed, m.table.mean.pairs);
}

int run_collection(const EvaluateOptions& o, const GlobalOptions& global) {
  const auto shapes = storage::read_labelled_collection(
      o.collection, {.load_meshes = needs_meshes(o), .allow_outside_meshes = global.allow_outside_meshes});
  const auto tasks = pairs_within_categories(shapes);
  std::vector<MethodTable> tables;
  for (const auto& dir : o.inputs) tables.push_back(score_folder(dir, shapes, tasks));
  for (const auto& method : o.methods) tables.push_back(score_method(method, shapes, tasks, o));
  if (global.json) {
    ordered_json doc{
        {"collection", o.collection}, {"shapes", shapes.size()}, {"pairs", tasks.size()}, {"methods", ordered_json::array()}};
    for (const auto& m : tables) {
      ordered_json jm{{"method", m.method}, {"from", m.from}, {"categories", ordered_json::array()}};
      for (const auto& row : m.table.categories) jm["categories"].push_back(row_json(row));
      jm["mean"] = row_json(m.table.mean);
      doc["methods"].push_back(jm);
    }
    std::cout << doc.dump(2) << "\n";
  } else {
    print_tables(tables, o.collection);
  }
  return kExitOk;
}

int run_pair(const EvaluateOptions& o, const GlobalOptions& global) {
  const StructureGraph source =
      storage::read_shape(o.source, {.load_meshes = needs_meshes(o), .allow_outside_meshes = global.allow_outside_meshes});
  const StructureGraph target =
      storage::read_shape(o.target, {.load_meshes = needs_meshes(o), .allow_outside_meshes = global.allow_outside_meshes});
  std::vector<PartPair> truth;
  try {
    truth = ground_truth_pairs(resolve_names(storage::read_correspondence_txt(o.truth), source, target));
  } catch (const NotFound& e) {
    throw FormatError(o.truth + ": " + e.what());
  }
  struct Row {
    std::string method, from;
    PairScore score;
  };
  std::vector<Row> rows;
  for (const auto& file : o.inputs) {
    const auto doc = storage::read_correspondence_json(file);
    const auto predicted = storage::resolve_pairs(doc, source, target, file);
    rows.push_back({doc.method, file, score_pairs(doc.error ? std::vector<PartPair>{} : predicted, truth)});
  }
  for (const auto& method : o.methods) {
    const workers::CorrespondenceParameters parameters = method_parameters(method, o.geotopo);
    const auto record = workers::run_correspondence_task({TaskId(0), ShapeId(0), ShapeId(1)}, source, target, parameters);
    if (!record.ok) spdlog::warn("{}", record.error);
    rows.push_back({method, "computed", score_pairs(record.ok ? record.correspondence.pairs() : std::vector<PartPair>{}, truth)});
  }
  if (global.json) {
    ordered_json doc{{"source", source.name},
                     {"target", target.name},
                     {"truth", o.truth},
                     {"truth_pairs", truth.size()},
                     {"methods", ordered_json::array()}};
    for (const auto& r : rows)
      doc["methods"].push_back({{"method", r.method},
                                {"from", r.from},
                                {"predicted", r.score.predicted},
                                {"correct", r.score.correct},
                                {"precision", r.score.precision},
                                {"recall", r.score.recall}});
    std::cout << doc.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("{} → {} against {} ({} pairs)\n\n", source.name, target.name, o.truth, truth.size());
  std::cout << fmt::format("{:<10} {:>9} {:>8} {:>9} {:>7}  {}\n", "method", "predicted", "correct", "precision", "recall",
                           "from");
  for (const auto& r : rows)
    std::cout << fmt::format("{:<10} {:>9} {:>8} {:>9.3f} {:>7.3f}  {}\n", r.method, r.score.predicted, r.score.correct,
                             r.score.precision, r.score.recall, r.from);
  return kExitOk;
}

}  // namespace

void add_evaluate_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd =
      app.add_subcommand("evaluate", "Precision/recall of part correspondences against ground truth (thesis Table 3.3)");
  cmd->add_option(
      "predictions", o->inputs,
      "Prediction folders written by `correspond --collection` (one method each); with --truth, prediction JSON files");
  cmd->add_option("--method", o->methods,
                  "Also run this matcher in memory and score it (repeatable): geotopo, baseline, or geotopo-nosym "
                  "(GeoTopo without symmetry-group nodes, thesis Table 3.3's \"no symmetry\" column)")
      ->check(CLI::IsMember({"geotopo", "baseline", kMethodGeoTopoNoSymmetry}));
  cmd->add_option("--collection", o->collection,
                  "Labelled collection DIR/<category>/<name>.xml (+ .labels): score every ordered pair within each category");
  cmd->add_option("--truth", o->truth, "Pair mode: a reference correspondence.txt as ground truth for --source → --target");
  cmd->add_option("--source", o->source, "Pair mode: the source shape file");
  cmd->add_option("--target", o->target, "Pair mode: the target shape file");
  cmd->add_option("--threads", o->threads, "Worker threads for --method runs (0 = all cores)")->check(thread_count());
  add_geotopo_flags(cmd, o->geotopo);
  cmd->footer(examples({"topomorph evaluate --method baseline --collection bench",
                        "topomorph evaluate --collection bench --method baseline --method geotopo --method geotopo-nosym",
                        "topomorph evaluate bench-pred --collection bench --json",
                        "topomorph evaluate --method baseline --truth ../shared/data/topoblend-CB1_CB2/correspondence.txt "
                        "--source ../shared/data/topoblend-CB1_CB2/Source/SimpleChair1.xml "
                        "--target ../shared/data/topoblend-CB1_CB2/Target/shortChair01.xml"}));
  cmd->callback([o, &global, &action] {
    const bool pair = !o->truth.empty() || !o->source.empty() || !o->target.empty();
    if (pair == !o->collection.empty())
      throw CLI::ValidationError("evaluate", "give either --collection DIR or --truth FILE --source SRC --target TGT");
    if (pair && (o->truth.empty() || o->source.empty() || o->target.empty()))
      throw CLI::ValidationError("evaluate", "pair mode needs all of --truth, --source and --target");
    if (o->inputs.empty() && o->methods.empty())
      throw CLI::ValidationError("evaluate", "nothing to score: give prediction folders/files or --method");
    action = [o, &global, pair] { return pair ? run_pair(*o, global) : run_collection(*o, global); };
  });
}

}  // namespace topomorph::engine
