// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: transitive shape correspondence (thesis §3.6.1, Fig. 3.14): the part correspondence of
// a pair composed through bridge shapes, beside the direct one, and the rule that picks one of them.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "core/collection/bridge_paths.h"
#include "core/collection/distance_matrix.h"
#include "core/evaluation/ground_truth.h"

namespace topomorph {

/// The relational composition of two part correspondences a ↔ b and b ↔ c: (p, r) for every part q
/// of b with (p, q) in `ab` and (q, r) in `bc` (thesis: a↔b1, a↔b2, c↔b1 ⇒ a↔c). Sorted, unique.
/// \param ab  (part of a, part of b) pairs;  bc  (part of b, part of c) pairs
[[nodiscard]] std::vector<PartPair> compose_correspondences(const std::vector<PartPair>& ab, const std::vector<PartPair>& bc);

/// Reads the stored correspondence of the shape pair (from, to) as (part of from, part of to) pairs;
/// a store keeps one correspondence per unordered pair, so a lookup with from > to transposes it.
/// May throw (the error propagates).
using CorrespondenceLookup = std::function<std::vector<PartPair>(std::size_t from, std::size_t to)>;

struct TransitiveOptions {
  std::size_t max_hops = 3;  ///< L: a bridge path has 2 .. L hops
  /// The rule: the composed correspondence is chosen when the bridge path's summed distance is below
  /// `path_ratio` × the direct distance (thesis Fig. 3.14: "a lower sum for the energy cost"), and
  /// only for pairs whose direct distance is at least `poor_distance` (a direct correspondence that
  /// is good enough is kept whatever the bridges cost).
  double path_ratio = 1.0;
  double poor_distance = 0.0;
};

/// The rule of `options` for one pair: true when the composed correspondence along `bridge` is
/// chosen over the direct one of distance `direct_distance` (NaN = the pair is missing: any bridge
/// is taken). False when no bridge was found.
/// \throw InvalidInput when path_ratio < 0 or poor_distance < 0
[[nodiscard]] bool chooses_bridge(double direct_distance, const BridgePath& bridge, const TransitiveOptions& options = {});

/// The stored correspondences composed hop by hop along `path` (compose_correspondences), sorted and
/// unique; empty when the path is empty. The lookup is called once per hop.
[[nodiscard]] std::vector<PartPair> compose_along(const BridgePath& path, const CorrespondenceLookup& lookup);

/// A pair's direct and transitive correspondence.
struct TransitiveCorrespondence {
  std::size_t source = 0, target = 0;
  double direct_distance = 0.0;    ///< d(source, target); NaN when the pair is missing
  std::vector<PartPair> direct;    ///< the stored correspondence (empty when the pair is missing)
  BridgePath bridge;               ///< the cheapest bridge path (not found: no composed correspondence)
  std::vector<PartPair> composed;  ///< the correspondence composed along `bridge`
  bool is_transitive = false;      ///< the rule chose `composed`
  [[nodiscard]] const std::vector<PartPair>& chosen() const { return is_transitive ? composed : direct; }
};

/// Finds the cheapest bridge path from source to target (find_bridge on `graph`), composes the
/// stored correspondences along it hop by hop, and applies the rule of `options`. A missing direct
/// pair (NaN distance) always takes a bridge when one exists. The lookup is called for the direct
/// pair (unless missing) and once per hop of the bridge.
/// \param d  the distances `graph` was built from (d(source, target) is the direct distance)
/// \throw InvalidInput when graph.size() != d.size(), path_ratio < 0 or poor_distance < 0; as find_bridge()
[[nodiscard]] TransitiveCorrespondence transitive_correspondence(const DistanceMatrix& d, const BridgeGraph& graph,
                                                                 std::size_t source, std::size_t target,
                                                                 const CorrespondenceLookup& lookup,
                                                                 const TransitiveOptions& options = {});

}  // namespace topomorph
