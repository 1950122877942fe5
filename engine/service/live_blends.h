// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: live in-betweens for the query service (thesis §5.2): the default-schedule in-between
// of a pair at any t from the store's shapes and the pair's stored correspondence, as `topomorph
// blend-at` computes it, and the meshes of live and stored in-betweens (engine's `mesh` pipeline).
//
// Preparing a pair (core/blend prepare_blend + default_blend_order) costs far more than one
// in-between, so prepared pairs are cached: a bounded, thread-safe cache whose first caller of a
// pair prepares it while later callers of the same pair wait for that one result (no duplicate
// work); the least recently used pair is dropped when the cache is full. A failed preparation is
// not cached. Meshes need the shapes' files (the store keeps graphs, not meshes): mesh plans are
// read from the files the store names, checked against the stored graphs, and cached likewise
// with their prepared part surfaces.
#pragma once

#include <cstdint>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "core/blend/blend_order.h"
#include "core/blend/blend_plan.h"
#include "core/blend/inbetween.h"
#include "core/blend/inbetween_mesh.h"
#include "core/graph/correspondence.h"
#include "storage/pair_record.h"

namespace topomorph::engine {

/// The correspondence a committed ok record holds, from shape `from` (record.source or
/// record.target) to the other: its matches in stored order with their origin, split form and cut
/// pieces (pieces index the many side: the targets of a split, the sources of a merge).
/// \pre record.ok; from is one of its two shapes
[[nodiscard]] Correspondence record_correspondence(const storage::PairRecord& record, std::uint32_t from);

/// A bounded map key → shared immutable value, made once per key by the first caller.
template <class Value>
class PreparedCache {
 public:
  explicit PreparedCache(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  /// The value of `key`, made by make() when absent (outside the lock; concurrent callers of the
  /// same key wait for it). An exception from make() reaches every waiter and is not cached.
  std::shared_ptr<const Value> get(std::uint64_t key, const std::function<Value()>& make) {
    std::promise<std::shared_ptr<const Value>> promise;
    std::shared_future<std::shared_ptr<const Value>> future;
    bool mine = false;
    {
      std::lock_guard lock(mutex_);
      const auto it = entries_.find(key);
      if (it != entries_.end()) {
        it->second.last_use = ++clock_;
        future = it->second.future;
      } else {
        if (entries_.size() >= capacity_) evict_oldest();
        future = promise.get_future().share();
        entries_.emplace(key, Entry{future, ++clock_});
        mine = true;
      }
    }
    if (mine) {
      try {
        promise.set_value(std::make_shared<const Value>(make()));
      } catch (...) {
        {
          std::lock_guard lock(mutex_);
          entries_.erase(key);
        }
        promise.set_exception(std::current_exception());
      }
    }
    return future.get();
  }

  [[nodiscard]] std::size_t size() const {
    std::lock_guard lock(mutex_);
    return entries_.size();
  }

 private:
  struct Entry {
    std::shared_future<std::shared_ptr<const Value>> future;
    std::uint64_t last_use = 0;
  };
  void evict_oldest() {
    auto oldest = entries_.begin();
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->second.last_use < oldest->second.last_use) oldest = it;
    if (oldest != entries_.end()) entries_.erase(oldest);  // waiters hold their own future
  }
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::map<std::uint64_t, Entry> entries_;
  std::uint64_t clock_ = 0;
};

/// A pair prepared for live in-betweens.
struct LivePair {
  std::shared_ptr<const BlendPlan> plan;
  BlendOrder order;  ///< default_blend_order(*plan)
};

/// A pair prepared for meshes: the plan of the shapes read with their meshes, and the prepared
/// surfaces of every blended node (blended_nodes), shared by every in-between of the pair.
struct MeshPair {
  std::shared_ptr<const BlendPlan> plan;
  BlendOrder order;
  BlendSurfaces surfaces;
};

/// Prepares a live pair: prepare_blend(source, target, correspondence) and its default order.
[[nodiscard]] LivePair prepare_live_pair(const StructureGraph& source, const StructureGraph& target,
                                         const Correspondence& correspondence);

/// Prepares a mesh pair from graphs that carry their meshes. \throw InvalidInput naming the part
/// whose mesh is missing or unusable
[[nodiscard]] MeshPair prepare_mesh_pair(const StructureGraph& source, const StructureGraph& target,
                                         const Correspondence& correspondence);

/// Whether two graphs have the same parts (names, kinds, controls within `tolerance` metres).
[[nodiscard]] bool same_skeletons(const StructureGraph& a, const StructureGraph& b, double tolerance);

/// The merged mesh of an in-between of a mesh pair (every part: moved, scaled, deformed or
/// reconstructed, in part order), CGAL implicit surfaces for parts in mid-blend.
[[nodiscard]] TriangleMesh mesh_of_inbetween(const MeshPair& pair, const InBetween& inbetween);

}  // namespace topomorph::engine
