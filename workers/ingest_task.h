// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the ingest task — one loaded shape graph in, one checked and measured record out.
#pragma once

#include <string>
#include <vector>

#include "core/common/ids.h"
#include "core/graph/shape_summary.h"
#include "core/graph/validate.h"

namespace topomorph::workers {

struct IngestTask {
  TaskId id;
  const StructureGraph* graph = nullptr;  ///< borrowed, immutable for the task's duration
};

/// Result of one ingest: the summary, or the validation problems / error that prevented it.
struct IngestRecord {
  TaskId id;
  bool ok = false;
  ShapeSummary summary;                 ///< valid when ok
  std::vector<ValidationIssue> issues;  ///< structural problems found (ok is false when any)
  std::string error;                    ///< an unexpected failure's message
};

/// Validates and summarizes; never throws (failures are returned inside the record).
[[nodiscard]] IngestRecord run_ingest_task(const IngestTask& task) noexcept;

}  // namespace topomorph::workers
