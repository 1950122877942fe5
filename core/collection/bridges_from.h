// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the cheapest bridge path from one shape to every other shape in one search (the
// streamed form of find_bridge that a collection-wide transitive analysis needs: n searches of
// O(max_hops · edges) instead of n² of them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/collection/bridge_paths.h"

namespace topomorph {

/// The bridges from one source: for every target t ≠ source, the cheapest path source → bridges → t
/// of 2 ≤ hops ≤ max_hops whose bridge shapes are distinct and differ from both ends — the path
/// find_bridge(graph, source, t, max_hops) returns. Immutable; paths are rebuilt on demand.
class BridgesFrom {
 public:
  [[nodiscard]] std::size_t source() const { return source_; }
  [[nodiscard]] std::size_t size() const { return best_cost_.size(); }
  [[nodiscard]] std::size_t max_hops() const { return max_hops_; }
  /// Whether a bridge to `target` exists (false for the source itself). \pre target < size()
  [[nodiscard]] bool found(std::size_t target) const { return best_hops_[target] != 0; }
  /// Summed edge distance of the cheapest bridge; +∞ when none. \pre target < size()
  [[nodiscard]] double cost(std::size_t target) const { return best_cost_[target]; }
  /// Hops of the cheapest bridge (0 when none). \pre target < size()
  [[nodiscard]] std::size_t hops(std::size_t target) const { return best_hops_[target]; }
  /// The cheapest bridge path (empty when none). O(hops). \pre target < size()
  [[nodiscard]] BridgePath path(std::size_t target) const;

 private:
  friend BridgesFrom find_bridges_from(const BridgeGraph& graph, std::size_t source, std::size_t max_hops);
  /// One walk kept at (hops, shape): its cost, its first bridge (the walk's second shape) and where
  /// it came from one hop earlier.
  struct Entry {
    double cost;
    std::uint32_t first;
    std::uint32_t previous;
    std::uint8_t previous_slot;
  };
  [[nodiscard]] const Entry& entry(std::size_t hops, std::size_t shape, std::size_t slot) const {
    return entries_[(hops * size() + shape) * 2 + slot];
  }
  std::size_t source_ = 0;
  std::size_t max_hops_ = 0;
  std::vector<Entry> entries_;  ///< (max_hops + 1) × n × 2
  std::vector<double> best_cost_;
  std::vector<std::uint8_t> best_hops_;
  std::vector<std::uint8_t> best_slot_;
};

/// The cheapest bridge path from `source` to every other shape: the same cost as find_bridge() for
/// each target, and the same path unless two paths tie in cost (ties: fewer hops, then the first
/// found). Hop-limited Bellman–Ford from the source over walks that never return to it, keeping at
/// every (hops, shape) the two cheapest walks with different first bridges: the cheapest walk to t
/// whose first bridge is not t itself is then one of them. Such a walk may pass t before its end,
/// but its prefix up to that first visit is a valid bridge of fewer hops and no greater cost, which
/// the strict comparisons prefer, so the chosen walk is a simple bridge path.
/// Cost O(max_hops · (edges + n)) time, O(max_hops · n) memory.
/// \throw InvalidInput when source ≥ graph.size(), max_hops < 2 or max_hops > 255
[[nodiscard]] BridgesFrom find_bridges_from(const BridgeGraph& graph, std::size_t source, std::size_t max_hops = 3);

}  // namespace topomorph
