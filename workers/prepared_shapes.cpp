// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: shapes prepared once per process.
#include "workers/prepared_shapes.h"

#include <exception>

namespace topomorph::workers {

std::size_t PreparedInputs::memory_bytes() const {
  std::size_t bytes = sizeof(*this) + error.capacity();
  if (geotopo) bytes += geotopo->memory_bytes();
  if (baseline) {
    for (const auto& points : baseline->part_points) bytes += points.capacity() * sizeof(Vec3);
    bytes += baseline->shape_points.capacity() * sizeof(Vec3) + baseline->part_kinds.size() * sizeof(PartKind);
  }
  return bytes;
}

PreparedInputs prepare_inputs(const StructureGraph& graph, const CorrespondenceParameters& parameters) noexcept {
  PreparedInputs p;
  p.graph = &graph;
  try {
    switch (parameters.method) {
      case MatchMethod::GeoTopo:
        p.geotopo.emplace(graph, parameters.geotopo);
        break;
      case MatchMethod::Baseline:
        p.baseline = prepare_baseline_shape(graph, parameters.baseline);
        break;
    }
  } catch (const std::exception& e) {
    p.geotopo.reset();
    p.baseline.reset();
    p.error = "shape '" + graph.name + "' cannot be prepared: " + e.what();
  } catch (...) {
    p.geotopo.reset();
    p.baseline.reset();
    p.error = "shape '" + graph.name + "' cannot be prepared: unknown error";
  }
  return p;
}

PreparedShapeCache::PreparedShapeCache(const std::vector<StructureGraph>& graphs, const CorrespondenceParameters& parameters,
                                       std::size_t budget_bytes)
    : graphs_(graphs), parameters_(parameters), budget_(budget_bytes) {}

std::shared_ptr<const PreparedInputs> PreparedShapeCache::get(ShapeId id) {
  const std::uint32_t key = id.value;
  std::shared_ptr<Slot> slot;
  {
    std::lock_guard lock(mutex_);
    ++stats_.requests;
    auto& s = slots_[key];
    if (!s) s = std::make_shared<Slot>();
    slot = s;
    if (const auto it = position_.find(key); it != position_.end()) recent_.splice(recent_.begin(), recent_, it->second);
  }
  std::lock_guard build(slot->mutex);
  if (slot->value) return slot->value;
  auto value = std::make_shared<const PreparedInputs>(prepare_inputs(graphs_[id.index()], parameters_));
  slot->value = value;
  account(id, slot, value->memory_bytes());
  return value;
}

void PreparedShapeCache::account(ShapeId id, const std::shared_ptr<Slot>& slot, std::size_t bytes) {
  std::lock_guard lock(mutex_);
  const std::uint32_t key = id.value;
  ++stats_.preparations;
  if (const auto it = position_.find(key); it != position_.end()) {
    // Prepared again by a task that fetched its slot just before an eviction: count it once.
    recent_.erase(it->second);
    stats_.bytes_held -= bytes_[key];
  }
  slots_[key] = slot;
  recent_.push_front(key);
  position_[key] = recent_.begin();
  bytes_[key] = bytes;
  stats_.bytes_held += bytes;
  // Drop the least recently used shapes beyond the budget; tasks holding one keep it alive until
  // they finish. The shape just prepared always stays.
  while (budget_ > 0 && stats_.bytes_held > budget_ && recent_.size() > 1) {
    const std::uint32_t old = recent_.back();
    recent_.pop_back();
    position_.erase(old);
    stats_.bytes_held -= bytes_[old];
    bytes_.erase(old);
    slots_.erase(old);
  }
  stats_.peak_bytes = std::max(stats_.peak_bytes, stats_.bytes_held);
}

PreparedShapeCache::Stats PreparedShapeCache::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace topomorph::workers
