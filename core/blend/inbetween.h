// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one in-between of a blend (thesis §4.4.5): the augmented graph's present nodes at one
// global time of one order, relinked, anchored and scored.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/blend/blend_plan.h"
#include "core/blend/inbetween_descriptor.h"
#include "core/blend/plausibility.h"

namespace topomorph {

/// Which geometry a part of an in-between shows.
enum class PartPhase : std::uint8_t {
  Source,    ///< its op has not started: the input source part (moved by relinking)
  Blending,  ///< mid-op: the morph of its aligned pair, or its growing / shrinking fold
  Target,    ///< its op is done: the input target part, in the blend frame (moved by relinking)
};

/// How an in-between is placed in space.
enum class BlendAnchor : std::uint8_t {
  /// Each connected part set hangs from its best root (BlendPlan::root_preference) at the root's own
  /// interpolated geometry; then the whole shape is moved along z so it stands on the floor
  /// interpolated between the source's and the target's lowest point with the global t. t = 0 and
  /// t = 1 give the inputs exactly. The default for full blends.
  Floor,
  /// Nodes of ops in no slot stay exactly where the source has them and the others are relinked to
  /// them (part blending, thesis §5.1.1: "the rest stays the source's").
  Pinned,
};

/// One in-between. Nodes not yet grown, already shrunk, a split source after its split starts and
/// merge pieces after their merge are omitted (not carried as inactive parts): `graph` holds the
/// present nodes only, in node order, named as their nodes, with the contacts active at this time
/// and the symmetry groups of each input whose members are all present and on that input's side
/// (generators re-detected). It always passes validate().
struct InBetween {
  StructureGraph graph;
  double t = 0.0;                  ///< global time along the order, [0, 1]
  std::size_t path = 0;            ///< path index (0 for blend_at)
  std::size_t index = 0;           ///< sample index along the path (0 for blend_at)
  std::vector<BlendNodeId> nodes;  ///< per part of graph: its augmented node
  std::vector<PartPhase> phases;   ///< per part
  /// Per part: the map applied by relinking and anchoring to the node's unplaced geometry at its local
  /// t (a translation, or a similarity for two-handle fits); unchanged parts are moved copies of their
  /// input part by this map.
  std::vector<Affine3> placement;
  IdVector<BlendNodeId, double> local_t;  ///< every node's local time (its op's), present or not
  PlausibilityScores scores;
  std::optional<InBetweenDescriptor> descriptor;  ///< set for kept in-betweens when BlendOptions::describe
};

/// The in-between of `order` at global time t (thesis §4.4.5): every op at its local time
/// clamp(tK − k, 0, 1) for slot k of K, geometric morphs (curves end-anchored, sheets by frame slerp),
/// grow / shrink folds from the seeds, contact coordinates and offsets interpolated, relinked by a
/// breadth-first pass from the roots (1 contact: translate; 2: two-handle similarity; more: translate
/// to the contacts' centroid), anchored, and scored by the filters (thesis §4.4.6).
/// Thread-safe (reads the plan only).
/// \throw InvalidInput for t outside [0, 1] or NaN; NotFound / InvalidInput for a malformed order.
[[nodiscard]] InBetween evaluate_inbetween(const BlendPlan& plan, const BlendOrder& order, double t,
                                           BlendAnchor anchor = BlendAnchor::Floor);

/// The in-between graph of `order` at t (evaluate_inbetween(...).graph).
[[nodiscard]] StructureGraph blend_at(const BlendPlan& plan, const BlendOrder& order, double t);

/// Re-scores an in-between from its graph's geometry (its nodes, local times and contacts as
/// evaluated): the filters applied to a graph a caller edited. \pre inbetween.nodes has one entry per
/// part of inbetween.graph and local_t one per plan node.
/// \throw InvalidInput when the in-between does not fit the plan.
[[nodiscard]] PlausibilityScores score_inbetween(const BlendPlan& plan, const InBetween& inbetween);

}  // namespace topomorph
