// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: augmented graphs (thesis §4.4.4): one node set for the source graph Ĝ and the target
// graph Ĝ′, with null nodes for unmatched parts, split and merge nodes, augmented edges and the
// quasi edge correspondence.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/blend/blend_ids.h"
#include "core/blend/part_alignment.h"
#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

/// What a node stands for. Every node carries the name of the input part it keeps (the role is this
/// field, never a name suffix).
enum class NodeRole : std::uint8_t {
  Morph,        ///< a 1 → 1 match: source part ↔ target part
  SplitPiece,   ///< target part k of a 1 → m split (a whole copy, or piece k of a cut source curve)
  SplitSource,  ///< the source part of a split as a whole; replaced by its pieces when the split starts
  MergePiece,   ///< source part k of a k → 1 merge, morphing into the whole target part
  MergeTarget,  ///< the target part of a merge; replaces the pieces when the merge ends
  Grow,         ///< a target part with no counterpart (a null node in Ĝ): grows from its seed
  Shrink,       ///< a source part with no counterpart (a null node in Ĝ′): shrinks to its seed
};

[[nodiscard]] const char* to_string(NodeRole role);

/// True for the roles a node keeps through the blend with one geometry on each side (Morph, the
/// split / merge pieces): the "solid" structure the null nodes attach to.
[[nodiscard]] constexpr bool is_blended_role(NodeRole r) {
  return r == NodeRole::Morph || r == NodeRole::SplitPiece || r == NodeRole::MergePiece;
}

inline constexpr std::uint32_t kNoFamily = 0xffffffffu;

/// One node of the augmented graphs. Geometry is in the blend frame (the target mapped into the
/// source's frame, BlendFrame), metres.
struct AugmentedNode {
  std::string name;  ///< unique among all nodes (see build_augmented_graph)
  NodeRole role = NodeRole::Morph;
  PartId source_part;                  ///< input source part; invalid for Grow and MergeTarget
  PartId target_part;                  ///< input target part; invalid for Shrink and SplitSource
  std::uint32_t family = kNoFamily;    ///< index into AugmentedGraph::families (split / merge nodes)
  SplitForm split = SplitForm::None;   ///< SplitPiece: Clone or Cut
  std::uint16_t piece = 0;             ///< SplitPiece of a Cut: which equal range of the source curve
  std::optional<PartGeometry> before;  ///< shape at local t = 0: the input source part (when it has one)
  std::optional<PartGeometry> after;   ///< shape at local t = 1: the input target part (when it has one)
  /// Morph, SplitPiece, MergePiece: the aligned pair the morph interpolates (same kind and count).
  /// Grow / Shrink: (seed point repeated, target) / (source, seed point repeated), filled by the plan.
  std::optional<AlignedPartPair> pair;

  [[nodiscard]] bool has_source_state() const { return before.has_value(); }
  [[nodiscard]] bool has_target_state() const { return after.has_value(); }
};

/// A split or merge: its whole node and its pieces, in target order (split) or source order (merge).
struct BlendFamily {
  bool is_split = true;
  SplitForm form = SplitForm::Clone;
  BlendNodeId whole;
  std::vector<BlendNodeId> pieces;
};

/// An edge as one input graph sees it.
struct EdgeSide {
  bool present = false;           ///< the pair is connected on this side (Ĝ for source, Ĝ′ for target)
  bool is_input_contact = false;  ///< from a contact of that input (not added by augmentation)
  ContactKind kind = ContactKind::Point;
  std::vector<PartCoord> on_a, on_b;  ///< coordinates on the nodes' input parts (pure states), ≥ 1 each
  PartCoord common_a, common_b;       ///< middle coordinates in the nodes' common parametrisation
  Vec3 delta = Vec3::Zero();          ///< contact offset P_b − P_a on this side, metres
};

/// How an edge's presence evolves (thesis §4.4.4 "Edge correspondence").
enum class EdgeLife : std::uint8_t {
  Shared,      ///< connected in both Ĝ and Ĝ′: present whenever both ends are
  SourceOnly,  ///< only in Ĝ: present while an end is still in its pure source state
  TargetOnly,  ///< only in Ĝ′: present once an end has reached its pure target state
};

struct AugmentedEdge {
  BlendNodeId a, b;
  EdgeSide source;
  EdgeSide target;
  EdgeLife life = EdgeLife::Shared;
  /// Both sides come from input contacts: the parts are connected in both inputs, and the
  /// part-connection filter checks this edge (thesis §4.4.6).
  [[nodiscard]] bool in_both_inputs() const { return source.is_input_contact && target.is_input_contact; }
  [[nodiscard]] BlendNodeId other(BlendNodeId n) const { return n == a ? b : a; }
};

/// Quasi edge correspondence of a crossing: a Morph node `owner` touching `from` in the source and
/// `to` in the target (thesis Fig. 4.7): during the owner's op the contact slides from one to the
/// other (the path lives in the plan).
struct CrossingContact {
  BlendNodeId owner;
  BlendEdgeId source_edge;  ///< SourceOnly edge (owner, from)
  BlendEdgeId target_edge;  ///< TargetOnly edge (owner, to)
};

/// The augmented node set with its edges (thesis §4.4.4). Immutable once built.
struct AugmentedGraph {
  IdVector<BlendNodeId, AugmentedNode> nodes;
  IdVector<BlendEdgeId, AugmentedEdge> edges;
  std::vector<BlendFamily> families;
  std::vector<CrossingContact> crossings;
  /// The node holding a source / target part in its pure state (Morph, MergePiece, Shrink, SplitSource
  /// for the source; Morph, SplitPiece, Grow, MergeTarget for the target); invalid when none.
  IdVector<PartId, BlendNodeId> node_of_source_part;
  IdVector<PartId, std::vector<BlendNodeId>> nodes_of_target_part;
  /// Matches after join_shared_parts() and the many-to-many decomposition, as blended.
  Correspondence resolved;

  [[nodiscard]] std::vector<BlendEdgeId> edges_of(BlendNodeId n) const;
};

/// Builds both augmented graphs over one node set (thesis §4.4.4).
///
/// - Matches are first joined (join_shared_parts). A many-to-many match (k > 1, m > 1) is decomposed
///   by part-centre proximity in the blend frame: greedy one-to-one pairs by ascending distance, then
///   each remaining target part joins its nearest source part (a clone split) or each remaining
///   source part its nearest target part (a merge).
/// - Nodes: Morph for 1 → 1; for 1 → m a SplitSource plus m SplitPieces (SplitForm::Cut honoured for a
///   curve source, piece k of the source curve → target[k]; a file's 1 → m, a sheet source or a
///   non-curve target is a Clone); for k → 1 k MergePieces plus a MergeTarget; Grow / Shrink for
///   unmatched target / source parts.
/// - Names: the source part's name for nodes holding a source part (Morph, SplitSource, MergePiece,
///   Shrink), the target part's name otherwise (SplitPiece, MergeTarget, Grow); a target name that is
///   already taken becomes "<name> (target)", then "<name> (target 2)", … so names are unique.
/// - Edges: every input contact, on the side it comes from, between the nodes holding its parts on
///   that side: the wholes (split source, merge target, or the part's one node) and the pieces whose
///   counterparts touch on the other input (a clone of a split source gets the source's contact when
///   its target part touches the other end's counterpart in the target; a cut piece when its range
///   holds the coordinate; merge pieces likewise for the merge target's target contacts); a contact
///   no piece qualifies for goes to the piece whose counterpart lies nearest the contact point. A
///   node pair connected on both sides is one Shared edge. Augmentation (thesis
///   §4.4.4): Ĝ gains the target's edges of split pieces ({split, original}, {split, split}), Ĝ′
///   the source's edges of merge pieces, with coordinates at the closest points of the two parts on
///   the side that lacked the edge, when those are within 0.05ℓ (ℓ the mean box diagonal: parts
///   apart on that side are not connected there). {null, null} and null ↔ seed connections are the plan's seeds.
/// - Crossings: on a Morph node, a SourceOnly edge to a Morph node and a TargetOnly edge to another
///   Morph node are paired by the distance of their coordinates on the owner (greedy).
///
/// `target` must already be in the blend frame. \pre both graphs pass validate().
/// \throw NotFound when a match names a part the graphs lack (naming the match and the id)
/// \throw InvalidInput for a match with an empty side
[[nodiscard]] AugmentedGraph build_augmented_graph(const StructureGraph& source, const StructureGraph& target,
                                                   const Correspondence& correspondence);

/// Checks that every part id of `correspondence` exists and no match has an empty side.
/// \throw NotFound / InvalidInput as build_augmented_graph.
void check_correspondence(const StructureGraph& source, const StructureGraph& target, const Correspondence& correspondence);

}  // namespace topomorph
