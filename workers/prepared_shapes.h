// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: shapes prepared once per process and shared by every correspondence task that reads
// them (ARCHITECTURE "Prepared once"): GeoTopo's samples in every alignment, the baseline's frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/baseline/correspond_baseline.h"
#include "core/common/ids.h"
#include "core/geotopo/correspond.h"
#include "core/graph/structure_graph.h"
#include "workers/correspondence_task.h"

namespace topomorph::workers {

/// One shape as correspondence tasks read it: what the chosen matcher prepares from the graph.
/// Immutable; shared across threads.
struct PreparedInputs {
  const StructureGraph* graph = nullptr;  ///< the input graph (owned by the caller)
  std::optional<PreparedShape> geotopo;   ///< MatchMethod::GeoTopo
  std::optional<BaselineShape> baseline;  ///< MatchMethod::Baseline
  std::string error;                      ///< why preparation failed (tasks on this shape fail with it)
  [[nodiscard]] std::size_t memory_bytes() const;
};

/// Prepares `graph` for `parameters.method`; never throws (a failure is recorded in `error`).
[[nodiscard]] PreparedInputs prepare_inputs(const StructureGraph& graph, const CorrespondenceParameters& parameters) noexcept;

/// Prepared shapes of a collection, built on first use and kept within a memory budget (least
/// recently used shapes beyond it are dropped and prepared again when asked for; results never
/// depend on the budget, only speed does). Thread-safety: get() may be called from many threads;
/// a shape is prepared by one of them while others asking for it wait.
class PreparedShapeCache {
 public:
  struct Stats {
    std::uint64_t requests = 0;
    std::uint64_t preparations = 0;  ///< > shape count only when the budget forced re-preparation
    std::size_t bytes_held = 0;
    std::size_t peak_bytes = 0;
  };

  /// `graphs` must outlive the cache. budget_bytes 0 = unbounded.
  PreparedShapeCache(const std::vector<StructureGraph>& graphs, const CorrespondenceParameters& parameters,
                     std::size_t budget_bytes);

  /// The prepared shape `id`. \pre id < graphs.size()
  [[nodiscard]] std::shared_ptr<const PreparedInputs> get(ShapeId id);
  [[nodiscard]] Stats stats() const;

 private:
  struct Slot {
    std::mutex mutex;
    std::shared_ptr<const PreparedInputs> value;
  };
  void account(ShapeId id, const std::shared_ptr<Slot>& slot, std::size_t bytes);

  const std::vector<StructureGraph>& graphs_;
  CorrespondenceParameters parameters_;
  std::size_t budget_;
  mutable std::mutex mutex_;  ///< guards everything below
  std::unordered_map<std::uint32_t, std::shared_ptr<Slot>> slots_;
  std::list<std::uint32_t> recent_;  ///< most recently used first
  std::unordered_map<std::uint32_t, std::list<std::uint32_t>::iterator> position_;
  std::unordered_map<std::uint32_t, std::size_t> bytes_;
  Stats stats_;
};

}  // namespace topomorph::workers
