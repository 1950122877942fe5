// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the GeoTopo correspondence (thesis chapter 3): both directions × alignment trials of the
// beam search, the lower energy kept.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "core/geotopo/beam_search.h"
#include "core/geotopo/energy.h"
#include "core/geotopo/geotopo_options.h"
#include "core/geotopo/shape_samples.h"
#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

/// A shape prepared once for every pair it takes part in: every alignment a search may read it in
/// — upright and turned 180° about +z, and, when it has a clear global mirror plane, turned 90° and
/// 270° (mirror-plane alignment). Immutable; share it across threads.
class PreparedShape {
 public:
  /// \throw InvalidInput naming the shape (see ShapeSamples).
  PreparedShape(const StructureGraph& graph, const GeoTopoOptions& options = {});
  [[nodiscard]] const ShapeSamples& upright() const { return upright_; }
  [[nodiscard]] const ShapeSamples& turned() const { return turned_; }
  /// Turned 90° (and 90° + 180°) about +z. \pre upright().mirror_axis() >= 0
  [[nodiscard]] const ShapeSamples& quarter() const { return *quarter_; }
  [[nodiscard]] const ShapeSamples& three_quarter() const { return *three_quarter_; }
  [[nodiscard]] bool has_quarter_turns() const { return quarter_.has_value(); }
  /// The input graph (meshes dropped: names, parts and contacts are what a result refers to).
  [[nodiscard]] const StructureGraph& input() const { return input_; }
  /// Bytes held, for memory bounds of shape caches.
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  StructureGraph input_;
  ShapeSamples upright_;
  ShapeSamples turned_;
  std::optional<ShapeSamples> quarter_;
  std::optional<ShapeSamples> three_quarter_;
};

/// Search statistics of one correspond() call.
struct SearchTrace {
  std::vector<SearchRun> runs;         ///< every directed search, in the order they ran
  std::size_t winner = 0;              ///< index into runs of the kept result
  std::size_t energy_evaluations = 0;  ///< Σ over runs
  std::size_t fallback_levels = 0;     ///< Σ over runs (levels where every candidate failed a gate)
  /// Alignment distance of the prepared shapes upright and with the target turned 180° under the
  /// test that decided (AlignmentOptions::turn_test; 0 when not computed), which decides the turn
  /// trials (turn_by_alignment).
  double alignment_upright = 0.0;
  double alignment_turned = 0.0;
};

/// The correspondence and its energy. Pairs are (source part, target part) whatever direction won.
struct GeoTopoResult {
  /// Every source part matched (coarse mode: the selected ones). Each match records its origin:
  /// Search (the beam search's assignment; `energy` belongs to these alone), Expansion (members
  /// of matched repeated arrays paired as a whole) or Coverage (coverage completion), and a split's
  /// form (Clone, or Cut with the piece each target received).
  Correspondence correspondence;
  std::vector<PartId> unmatched_source;
  std::vector<PartId> unmatched_target;
  /// Energy of the returned correspondence (the winning search's, GeoTopoOptions::energy_form): the
  /// correspondence distance. The same for (a, b) and (b, a). Under DirectionRule::LowerEnergy it is
  /// min(energy_forward, energy_backward).
  double energy = 0.0;
  double energy_forward = 0.0;   ///< the source → target search the direction rule prefers
  double energy_backward = 0.0;  ///< the target → source one (= forward when not searched)
  bool reversed = false;         ///< the backward search won
  bool turned = false;           ///< the winning search turned its target 180° about +z
  /// Quarter turns (0-3, counter-clockwise about +z through the bottom centre of the input
  /// target's box, at unit height) that align the input target with the input source in the
  /// winning search: how blending or display must turn the target to face like the source.
  int target_quarter_turns = 0;
  CorrespondenceEnergy terms;  ///< terms of the winning search
  /// The winning search's deformed source (the input target when reversed), in the input frame of
  /// the shape it was fitted to; split copies are extra parts named "<part>[k]"; meshes dropped.
  StructureGraph deformed;
  SearchTrace trace;
};

/// GeoTopo correspondence of two shapes (thesis §3.3-3.5, ALGORITHM-NOTES "Correspondence"): both
/// shapes scaled to unit height; beam searches source → target and (both_directions) target →
/// source, each with the target upright and (try_turn) turned 180° about +z, and a 90° turn when the
/// global mirror planes differ (align_reflection_planes); the direction rule picks the winner
/// (default: the lower summed energy, thesis §3.5).
/// Typical cost: a few milliseconds per pair of ~10-part shapes on one core.
/// Thread-safe: many threads may call it at once on the same shapes.
/// \pre both graphs pass validate() and have ≥ 1 part.
/// \throw InvalidInput naming the shape and the problem (empty graph, NaN, dangling ids, …)
[[nodiscard]] GeoTopoResult correspond(const StructureGraph& source, const StructureGraph& target,
                                       const GeoTopoOptions& options = {});

/// The same on shapes prepared once (all-pairs use); `options` must match those of the preparation
/// for the sampling fields.
[[nodiscard]] GeoTopoResult correspond(const PreparedShape& source, const PreparedShape& target,
                                       const GeoTopoOptions& options = {});

}  // namespace topomorph
