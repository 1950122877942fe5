// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: seed regions of null nodes (thesis §4.4.3): where a part missing on one side grows
// from, or shrinks to.
#pragma once

#include <optional>
#include <vector>

#include "core/blend/augmented_graph.h"
#include "core/blend/structure_path.h"

namespace topomorph {

/// How a Grow or Shrink node is attached while its op runs.
enum class SeedKind : std::uint8_t {
  Free,        ///< no contact on its side: scales about its own centre where it is
  OnePoint,    ///< one seed part: folds to / unfolds from a point attached to it
  TwoHandles,  ///< two parts of a symmetry group: both ends slide along the structure from the central joint
};

/// Ordering constraints a seed puts on the ops (the seed node must exist while the null node moves).
enum class SeedDependency : std::uint8_t {
  AfterSeedDone,     ///< grow after the seed node's op has finished (seed is a grown / split / merged node)
  BeforeSeedStarts,  ///< shrink before the seed node's op starts (seed is a shrinking / split / merging node)
};

/// The seed of one null node. Coordinates are in the common parametrisation of their node; the
/// null node's own coordinates are on its input part.
struct NullSeed {
  BlendNodeId node;
  SeedKind kind = SeedKind::Free;
  // OnePoint
  BlendNodeId seed;           ///< the seed part's node
  PartCoord seed_at;          ///< seed region on the seed part: natural continuation of the null part
  PartCoord contact_at;       ///< the contact on the seed part in the null node's pure state
  PartCoord self_at;          ///< the null part's point that stays on the seed (its contact coordinate)
  Vec3 delta = Vec3::Zero();  ///< null point − seed point in the pure state (the contact gap), metres
  // TwoHandles
  StructurePath path;        ///< from handle a's contact to handle b's contact; the seed is its middle
  PartCoord self_a, self_b;  ///< the null part's coordinates at handles a and b
  Vec3 delta_a = Vec3::Zero(), delta_b = Vec3::Zero();
  // Ordering
  std::optional<SeedDependency> dependency;  ///< on `seed` (OnePoint only; paths run over Morph nodes)
  Vec3 seed_position = Vec3::Zero();         ///< where the part is collapsed, on its side's geometry, metres
};

/// Seeds of every Grow and Shrink node (thesis §4.4.3), in node order. Seeds form a forest pointing
/// at the rest of the structure: a null node touching other nodes seeds on those; a null node touching
/// only null nodes seeds on one a step nearer such an anchor; a set of null nodes touching nothing else
/// (a sub-assembly missing on one side) grows in place from its most connected member (Free). Among the
/// allowed neighbours: a node with one neighbour
/// on its side gets a OnePoint seed on it, the seed region found by natural continuation: the point
/// of the neighbour closest to the tangent ray leaving the null part at its contact (for contacts at
/// the part's boundary; interior contacts and continuations landing farther than half the part's
/// diagonal from the contact use the contact itself). With several neighbours, the most prominent
/// symmetry group among them (rotation before reflection, higher order first, ties by the distance
/// of the group's centroid to the part's) gives TwoHandles over its two members whose contacts are
/// farthest apart: the structure path between the two contacts, whose middle is the central joint
/// (on the part joining them, or where they meet), drives both ends; when no path over Morph nodes
/// exists, or no group qualifies, a OnePoint seed on the best neighbour: the one leading to the
/// largest part of the structure once the null part (and the unmatched members of its group) is
/// removed, then Morph nodes first, higher valence, nearer centroid. Members of one symmetry group choose symmetrically: later
/// members prefer a neighbour in the group of the first member's seed. `source` and `target` are the
/// input graphs, the target in the blend frame.
[[nodiscard]] std::vector<NullSeed> find_null_seeds(const AugmentedGraph& graph, const StructureGraph& source,
                                                    const StructureGraph& target);

}  // namespace topomorph
