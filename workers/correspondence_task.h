// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the correspondence task — one ordered shape pair in, one record out.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/baseline/correspond_baseline.h"
#include "core/common/ids.h"
#include "core/geotopo/geotopo_options.h"
#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"

namespace topomorph::workers {

/// Which matcher computes a correspondence.
enum class MatchMethod { GeoTopo, Baseline };

[[nodiscard]] const char* to_string(MatchMethod method);
/// Parses "geotopo" / "baseline". \throw InvalidInput naming the text.
[[nodiscard]] MatchMethod parse_match_method(const std::string& text);

/// Everything besides the two shapes that determines a result (recorded in stores as
/// describe_parameters() text, workers/correspondence_parameters.h, so a run with other parameters
/// is never mixed into an existing store).
struct CorrespondenceParameters {
  MatchMethod method = MatchMethod::GeoTopo;
  std::uint64_t seed = 0;      ///< run seed; a task's randomness derives from task_seed(seed, task id)
  BaselineOptions baseline{};  ///< used when method == Baseline (thesis §4.4.2 defaults)
  GeoTopoOptions geotopo{};    ///< used when method == GeoTopo (ALGORITHM-NOTES defaults)
};

/// Match `source` onto `target` (both indices into the caller's shape list).
struct CorrespondenceTask {
  TaskId id;
  ShapeId source;
  ShapeId target;
};

/// The GeoTopo energy split into its terms (thesis Eq. 3.1): Ed, Ec, Es, each in [0, 1].
struct EnergyTerms {
  double deformation = 0.0;
  double connectivity = 0.0;
  double split = 0.0;
  bool operator==(const EnergyTerms&) const = default;
};

/// One task's result. Deterministic fields only, apart from `seconds`, so records compare
/// byte-for-byte across thread and rank counts when `seconds` is left out.
struct CorrespondenceRecord {
  TaskId id;
  ShapeId source;
  ShapeId target;
  MatchMethod method = MatchMethod::GeoTopo;
  bool ok = false;
  std::string error;  ///< why the task failed (ok == false), naming the shapes

  /// Correspondence distance of the pair (the lower directed energy for GeoTopo), finite when ok.
  double energy = std::numeric_limits<double>::quiet_NaN();
  double energy_forward = std::numeric_limits<double>::quiet_NaN();   ///< source → target search
  double energy_backward = std::numeric_limits<double>::quiet_NaN();  ///< target → source search
  bool reversed = false;  ///< true when the backward search won (pairs are still source → target)
  /// Quarter turns about +z that align the target with the source (GeoTopoResult); 0 for baseline.
  int target_quarter_turns = 0;
  EnergyTerms terms;  ///< terms of the winning search

  /// Matches as (source parts, target parts), each with its origin and split form.
  Correspondence correspondence;
  std::vector<PartId> unmatched_source;
  std::vector<PartId> unmatched_target;
  double seconds = 0.0;  ///< wall time of the task (not deterministic; never part of comparisons)
};

struct PreparedInputs;

/// Runs one task on shapes prepared once (workers/prepared_shapes.h) for `parameters.method`; safe
/// to call from many threads at once on shared inputs. Never throws: failures (including a shape
/// whose preparation failed) come back as ok == false with the message in `error`.
[[nodiscard]] CorrespondenceRecord run_correspondence_task(const CorrespondenceTask& task, const PreparedInputs& source,
                                                           const PreparedInputs& target,
                                                           const CorrespondenceParameters& parameters) noexcept;

/// One-off form: prepares both shapes, then runs the task.
[[nodiscard]] CorrespondenceRecord run_correspondence_task(const CorrespondenceTask& task, const StructureGraph& source,
                                                           const StructureGraph& target,
                                                           const CorrespondenceParameters& parameters) noexcept;

}  // namespace topomorph::workers
