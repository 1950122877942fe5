// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the ingest task.
#include "workers/ingest_task.h"

#include <exception>

namespace topomorph::workers {

IngestRecord run_ingest_task(const IngestTask& task) noexcept {
  IngestRecord record;
  record.id = task.id;
  try {
    if (task.graph == nullptr) {
      record.error = "ingest task " + std::to_string(task.id.value) + " has no graph";
      return record;
    }
    record.issues = validate(*task.graph);
    if (!record.issues.empty()) return record;
    record.summary = summarize(*task.graph);
    record.ok = true;
  } catch (const std::exception& e) {
    record.error = "ingest task " + std::to_string(task.id.value) + ": " + e.what();
  }
  return record;
}

}  // namespace topomorph::workers
