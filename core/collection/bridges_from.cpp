// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: single-source bridge paths.
#include "core/collection/bridges_from.h"

#include <cassert>
#include <limits>
#include <string>

#include "core/common/errors.h"

namespace topomorph {

BridgePath BridgesFrom::path(std::size_t target) const {
  const std::size_t hops = best_hops_[target];
  if (hops == 0) return {};
  BridgePath out;
  out.cost = best_cost_[target];
  out.shapes.assign(hops + 1, 0);
  std::size_t shape = target, slot = best_slot_[target];
  for (std::size_t h = hops; h > 0; --h) {
    out.shapes[h] = shape;
    const Entry& e = entry(h, shape, slot);
    shape = e.previous;
    slot = e.previous_slot;
  }
  out.shapes[0] = shape;
  assert(shape == source_ && "a bridge walk starts at its source");
  return out;
}

BridgesFrom find_bridges_from(const BridgeGraph& graph, std::size_t source, std::size_t max_hops) {
  const std::size_t n = graph.size();
  TOPOMORPH_CHECK(source < n,
                  "find_bridges_from: shape " + std::to_string(source) + " outside the " + std::to_string(n) + " shapes");
  TOPOMORPH_CHECK(max_hops >= 2 && max_hops <= 255,
                  "find_bridges_from: max_hops must be in [2, 255] (got " + std::to_string(max_hops) + ")");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // A label no shape has marks an empty slot, so an empty slot never shares a first bridge.
  const auto none = static_cast<std::uint32_t>(n);
  using Entry = BridgesFrom::Entry;
  BridgesFrom out;
  out.source_ = source;
  out.max_hops_ = max_hops;
  out.entries_.assign((max_hops + 1) * n * 2, Entry{kInf, none, none, 0});
  const auto slots = [&out, n](std::size_t h, std::size_t v) { return &out.entries_[(h * n + v) * 2]; };
  // Keeps the two cheapest walks with different first bridges at one (hops, shape); strict
  // comparisons keep the earlier of two equal walks.
  const auto offer = [](Entry* e, const Entry& c) {
    if (c.first == e[0].first) {
      if (c.cost < e[0].cost) e[0] = c;
    } else if (c.first == e[1].first) {
      if (c.cost < e[1].cost) {
        e[1] = c;
        if (e[1].cost < e[0].cost) std::swap(e[0], e[1]);
      }
    } else if (c.cost < e[0].cost) {
      e[1] = e[0];
      e[0] = c;
    } else if (c.cost < e[1].cost) {
      e[1] = c;
    }
  };
  for (const BridgeEdge& e : graph.edges(source))
    if (e.to != source)
      offer(slots(1, e.to), Entry{e.distance, static_cast<std::uint32_t>(e.to), static_cast<std::uint32_t>(source), 0});
  for (std::size_t h = 2; h <= max_hops; ++h)
    for (std::size_t u = 0; u < n; ++u) {
      if (u == source) continue;
      const Entry* from = slots(h - 1, u);
      for (std::uint8_t slot = 0; slot < 2; ++slot) {
        if (from[slot].cost == kInf) continue;
        for (const BridgeEdge& e : graph.edges(u)) {
          if (e.to == source) continue;
          offer(slots(h, e.to), Entry{from[slot].cost + e.distance, from[slot].first, static_cast<std::uint32_t>(u), slot});
        }
      }
    }
  out.best_cost_.assign(n, kInf);
  out.best_hops_.assign(n, 0);
  out.best_slot_.assign(n, 0);
  for (std::size_t t = 0; t < n; ++t) {
    if (t == source) continue;
    for (std::size_t h = 2; h <= max_hops; ++h) {
      // The cheapest walk whose first bridge is not the target itself (that walk would start with
      // the direct edge, which is no bridge).
      const Entry* e = slots(h, t);
      const std::uint8_t slot = e[0].first == t ? 1 : 0;
      if (e[slot].cost < out.best_cost_[t]) {
        out.best_cost_[t] = e[slot].cost;
        out.best_hops_[t] = static_cast<std::uint8_t>(h);
        out.best_slot_[t] = slot;
      }
    }
  }
  return out;
}

}  // namespace topomorph
