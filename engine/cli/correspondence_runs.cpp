// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: running a method over a labelled collection, and scoring it.
#include "engine/cli/correspondence_runs.h"

#include "scheduler/local_executor.h"

namespace topomorph::engine {

workers::CorrespondenceParameters method_parameters(const std::string& name, const GeoTopoOptions& geotopo) {
  workers::CorrespondenceParameters p;
  p.geotopo = geotopo;
  if (name == kMethodGeoTopoNoSymmetry) {
    p.method = workers::MatchMethod::GeoTopo;
    p.geotopo.use_symmetry = false;
    return p;
  }
  p.method = workers::parse_match_method(name);
  return p;
}

storage::CorrespondenceDocument to_document(const workers::CorrespondenceRecord& record, const StructureGraph& source,
                                            const StructureGraph& target) {
  storage::CorrespondenceDocument d;
  d.source = source.name;
  d.target = target.name;
  d.method = workers::to_string(record.method);
  d.seconds = record.seconds;
  if (!record.ok) {
    d.error = record.error;
    return d;
  }
  d.energy = record.energy;
  for (const auto& [s, t] : record.correspondence.pairs()) d.pairs.emplace_back(source.parts[s].name, target.parts[t].name);
  for (PartId p : record.unmatched_source) d.unmatched_source.push_back(source.parts[p].name);
  for (PartId p : record.unmatched_target) d.unmatched_target.push_back(target.parts[p].name);
  return d;
}

std::vector<workers::CorrespondenceTask> pairs_within_categories(const std::vector<storage::LabelledShape>& shapes) {
  std::vector<workers::CorrespondenceTask> tasks;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j)
      if (i != j && shapes[i].category == shapes[j].category) tasks.push_back({TaskId(tasks.size()), ShapeId(i), ShapeId(j)});
  return tasks;
}

std::vector<workers::CorrespondenceRecord> run_tasks(const std::vector<storage::LabelledShape>& shapes,
                                                     const std::vector<workers::CorrespondenceTask>& tasks,
                                                     const workers::CorrespondenceParameters& parameters, std::size_t threads) {
  const scheduler::LocalExecutor executor(threads);
  return executor.map(tasks, [&](const workers::CorrespondenceTask& task) {
    return workers::run_correspondence_task(task, shapes[task.source.index()].graph, shapes[task.target.index()].graph,
                                            parameters);
  });
}

std::filesystem::path prediction_path(const std::filesystem::path& prediction_dir, const storage::LabelledShape& source,
                                      const storage::LabelledShape& target) {
  return prediction_dir / source.category / (source.graph.name + "__" + target.graph.name + ".json");
}

ScoredPair score(const storage::LabelledShape& source, const storage::LabelledShape& target,
                 const std::vector<PartPair>& predicted, bool failed) {
  return {.category = source.category, .evaluation = evaluate_pair(predicted, source.labels, target.labels), .failed = failed};
}

}  // namespace topomorph::engine
