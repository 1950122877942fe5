// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: how much of each shape's structure a part correspondence leaves without a counterpart
// (issue 12: the thesis' distance "would tend to favor matching the simpler model to the more complex
// one", leaving the other's extra structure unmatched for free; this measures that structure).
#pragma once

#include <span>

#include "core/common/ids.h"
#include "core/evaluation/ground_truth.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

/// Per part, the expected number of uniform samples at spacing h on the shape scaled to unit height
/// (normalization_transform, the frame GeoTopo compares shapes in): curve length / h, sheet area / h²,
/// at least 1 (a part, however small, is some structure). Samples rather than raw extents so curves
/// and sheets add up in one unit; h = 0.1 samples the unit height ten times.
/// \throw InvalidInput when spacing is not > 0 or a part's extent is not finite
[[nodiscard]] IdVector<PartId, double> structure_samples(const StructureGraph& graph, double spacing = 0.1);

/// What a part counts as covered by.
enum class CoverageRule {
  /// Sample for sample (default): the correspondence's matches are joined into groups of parts that
  /// share a part (join_shared_parts; the connected components of the pair graph), and a group with
  /// S source and T target samples covers min(S, T) samples on each side — a seat matched to a bed
  /// base eleven times its size covers the seat but only a ninth of the base. Unmatched parts cover
  /// nothing.
  Balanced,
  /// Part for part: every part named by a pair is covered whole; only unmatched parts count.
  UnmatchedParts,
};

/// The share of each side's samples left uncovered, each in [0, 1].
struct UncoveredShares {
  double source = 0.0;
  double target = 0.0;
  bool operator==(const UncoveredShares&) const = default;
};

/// Shares of source and target structure (structure_samples) that the correspondence `pairs`
/// (source part, target part) leaves uncovered under `rule`. A side of zero samples is 0 uncovered.
/// \param source_samples, target_samples  structure_samples() of each shape (computed once per shape)
/// \throw InvalidInput naming the pair whose part id is out of range
[[nodiscard]] UncoveredShares uncovered_shares(const IdVector<PartId, double>& source_samples,
                                               const IdVector<PartId, double>& target_samples, std::span<const PartPair> pairs,
                                               CoverageRule rule = CoverageRule::Balanced);

}  // namespace topomorph
