// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what `correspond` and `evaluate` share — running a method over the ordered pairs of a
// labelled collection, turning records into documents, and scoring them against the labels.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/evaluation/evaluation_table.h"
#include "storage/correspondence_json.h"
#include "storage/labelled_collection.h"
#include "workers/correspondence_task.h"

namespace topomorph::engine {

/// Matcher names the CLI takes: the workers' methods, plus engine-level variants of them.
inline constexpr const char* kMethodGeoTopoNoSymmetry = "geotopo-nosym";

/// The parameters of the named matcher: "geotopo" (with `geotopo`), "baseline", or
/// "geotopo-nosym" — GeoTopo with `geotopo` but no symmetry-group nodes (use_symmetry off; thesis
/// Table 3.3's "no symmetry" column). \throw InvalidInput naming an unknown name
[[nodiscard]] workers::CorrespondenceParameters method_parameters(const std::string& name, const GeoTopoOptions& geotopo);

/// The record as the JSON contract stores it: part ids → the shapes' part names.
[[nodiscard]] storage::CorrespondenceDocument to_document(const workers::CorrespondenceRecord& record,
                                                          const StructureGraph& source, const StructureGraph& target);

/// Every ordered pair (i, j), i ≠ j, of shapes within the same category, in collection order
/// (category, source, target); task ids count from 0 in that order.
[[nodiscard]] std::vector<workers::CorrespondenceTask> pairs_within_categories(const std::vector<storage::LabelledShape>& shapes);

/// Runs the tasks on `threads` oneTBB workers (0 = all cores); records in task order.
[[nodiscard]] std::vector<workers::CorrespondenceRecord> run_tasks(const std::vector<storage::LabelledShape>& shapes,
                                                                   const std::vector<workers::CorrespondenceTask>& tasks,
                                                                   const workers::CorrespondenceParameters& parameters,
                                                                   std::size_t threads);

/// Where a collection run stores the prediction of one ordered pair:
/// PREDDIR/<category>/<source>__<target>.json.
[[nodiscard]] std::filesystem::path prediction_path(const std::filesystem::path& prediction_dir,
                                                    const storage::LabelledShape& source, const storage::LabelledShape& target);

/// One pair's score from its predicted pairs (a failed pair scores as an empty prediction).
[[nodiscard]] ScoredPair score(const storage::LabelledShape& source, const storage::LabelledShape& target,
                               const std::vector<PartPair>& predicted, bool failed);

}  // namespace topomorph::engine
