// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the correspondence task.
#include "workers/correspondence_task.h"

#include <chrono>
#include <exception>

#include "core/common/errors.h"
#include "core/geotopo/correspond.h"
#include "workers/prepared_shapes.h"

namespace topomorph::workers {
namespace {

std::string pair_text(const CorrespondenceTask& task, const StructureGraph& source, const StructureGraph& target) {
  return "correspondence task " + std::to_string(task.id.value) + " ('" + source.name + "' → '" + target.name + "')";
}

/// The baseline is symmetric up to ties (Hausdorff costs, a rigid front/back turn), so it runs
/// once and reports the same energy for both directions.
void run_baseline(CorrespondenceRecord& record, const PreparedInputs& source, const PreparedInputs& target,
                  const BaselineOptions& options) {
  TOPOMORPH_CHECK(source.baseline && target.baseline, "shapes were prepared for another matcher than the baseline");
  BaselineResult result = correspond_baseline(*source.baseline, *target.baseline, options);
  record.energy = record.energy_forward = record.energy_backward = result.energy;
  record.reversed = false;
  record.correspondence = std::move(result.correspondence);
  record.unmatched_source = unmatched_source(record.correspondence, *source.graph);
  record.unmatched_target = unmatched_target(record.correspondence, *target.graph);
  record.ok = true;
}

/// GeoTopo searches both directions; the record keeps both directed energies and the winner's
/// correspondence as (source part, target part) pairs.
void run_geotopo(CorrespondenceRecord& record, const PreparedInputs& source, const PreparedInputs& target,
                 const GeoTopoOptions& options) {
  TOPOMORPH_CHECK(source.geotopo && target.geotopo, "shapes were prepared for another matcher than GeoTopo");
  GeoTopoOptions o = options;
  o.keep_deformed = false;
  GeoTopoResult result = correspond(*source.geotopo, *target.geotopo, o);
  record.energy = result.energy;
  record.energy_forward = result.energy_forward;
  record.energy_backward = result.energy_backward;
  record.reversed = result.reversed;
  record.target_quarter_turns = result.target_quarter_turns;
  record.terms = {result.terms.deformation, result.terms.connectivity, result.terms.split};
  record.correspondence = std::move(result.correspondence);
  record.unmatched_source = std::move(result.unmatched_source);
  record.unmatched_target = std::move(result.unmatched_target);
  record.ok = true;
}

}  // namespace

const char* to_string(MatchMethod method) {
  switch (method) {
    case MatchMethod::GeoTopo:
      return "geotopo";
    case MatchMethod::Baseline:
      return "baseline";
  }
  return "unknown";
}

MatchMethod parse_match_method(const std::string& text) {
  if (text == "geotopo") return MatchMethod::GeoTopo;
  if (text == "baseline") return MatchMethod::Baseline;
  throw InvalidInput("unknown correspondence method '" + text + "' (expected geotopo or baseline)");
}

CorrespondenceRecord run_correspondence_task(const CorrespondenceTask& task, const StructureGraph& source,
                                             const StructureGraph& target, const CorrespondenceParameters& parameters) noexcept {
  const auto start = std::chrono::steady_clock::now();
  const PreparedInputs s = prepare_inputs(source, parameters), t = prepare_inputs(target, parameters);
  CorrespondenceRecord record = run_correspondence_task(task, s, t, parameters);
  // The preparation is part of a one-off task's time.
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

CorrespondenceRecord run_correspondence_task(const CorrespondenceTask& task, const PreparedInputs& source_inputs,
                                             const PreparedInputs& target_inputs,
                                             const CorrespondenceParameters& parameters) noexcept {
  const auto start = std::chrono::steady_clock::now();
  const StructureGraph& source = *source_inputs.graph;
  const StructureGraph& target = *target_inputs.graph;
  const auto fresh = [&] {
    CorrespondenceRecord r;
    r.id = task.id;
    r.source = task.source;
    r.target = task.target;
    r.method = parameters.method;
    return r;
  };
  CorrespondenceRecord record = fresh();
  try {
    for (const PreparedInputs* p : {&source_inputs, &target_inputs})
      if (!p->error.empty()) throw InvalidInput(p->error);
    switch (parameters.method) {
      case MatchMethod::Baseline:
        run_baseline(record, source_inputs, target_inputs, parameters.baseline);
        break;
      case MatchMethod::GeoTopo:
        run_geotopo(record, source_inputs, target_inputs, parameters.geotopo);
        break;
    }
  } catch (const std::exception& e) {
    record = fresh();  // nothing half-filled survives a failure
    record.error = pair_text(task, source, target) + ": " + e.what();
  } catch (...) {
    record = fresh();  // nothing half-filled survives a failure
    record.error = pair_text(task, source, target) + ": unknown error";
  }
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

}  // namespace topomorph::workers
