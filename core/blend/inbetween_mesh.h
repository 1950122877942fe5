// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the meshes of one in-between (thesis §4.4.8 "meshes on demand"): every present part's
// surface from its input meshes, reconstructed only for the parts in mid-blend.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/blend/blend_plan.h"
#include "core/blend/inbetween.h"
#include "core/blend/part_surface.h"
#include "core/blend/reconstruct_part.h"
#include "core/geometry/triangle_mesh.h"

namespace topomorph {

/// The prepared surfaces of a blend plan's aligned part pairs (PartSurfacePair per node), made
/// once per pair by prepare_blend_surfaces() and reused by every in-between of any path of it.
/// Immutable afterwards: any number of threads may read it at once.
class BlendSurfaces {
 public:
  /// The prepared pair of node n, or nullptr when n was not prepared (or has no aligned pair).
  [[nodiscard]] const PartSurfacePair* find(BlendNodeId n) const {
    return n.index() < pairs_.size() && pairs_[n.index()] ? &*pairs_[n.index()] : nullptr;
  }
  [[nodiscard]] std::size_t prepared_count() const;
  /// Bytes the prepared pairs hold (PartSurfacePair::memory_bytes summed).
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  friend BlendSurfaces prepare_blend_surfaces(const BlendPlan&, std::span<const BlendNodeId>, const PartSurfaceOptions&);
  std::vector<std::optional<PartSurfacePair>> pairs_;  // per node
};

/// The nodes whose surface an in-between reconstructs: its parts in the Blending phase whose node
/// has two input sides (Morph, SplitPiece, MergePiece), in part order. Others need no preparation.
[[nodiscard]] std::vector<BlendNodeId> nodes_to_reconstruct(const BlendPlan& plan, const InBetween& inbetween);

/// Every node with an aligned pair and two input sides (Morph, SplitPiece, MergePiece): what a
/// caller meshing many in-betweens of one plan prepares once.
[[nodiscard]] std::vector<BlendNodeId> blended_nodes(const BlendPlan& plan);

/// Prepares the surfaces of exactly `nodes` (none when empty): prepare_part_surface() on each
/// node's aligned pair (source and target skeleton in one parametrisation, blend frame) with the
/// source part's mesh and the target part's mesh in the blend frame (BlendPlan::target()). A cut
/// split piece encodes the whole source mesh against its piece of the curve, so at the start of
/// the split the pieces together show the source part. Listed nodes without two input sides
/// (Grow, Shrink, SplitSource, MergeTarget) are skipped: their meshes are moved or scaled copies
/// (mesh_inbetween). Memory: at most PartSurfaceOptions' sample budget per node (≈ 1.7 MB at the
/// defaults) plus copies of its two meshes.
/// \throw InvalidInput naming the shape and part: an input part of a listed node has no mesh, or
/// what prepare_part_surface() rejects; NotFound for a node id the plan lacks.
[[nodiscard]] BlendSurfaces prepare_blend_surfaces(const BlendPlan& plan, std::span<const BlendNodeId> nodes,
                                                   const PartSurfaceOptions& options = {});

/// How a part's mesh in an in-between was made.
enum class InBetweenPartMesh : std::uint8_t {
  MovedSource,    ///< the source part's mesh under the part's placement (a rigid move or similarity)
  MovedTarget,    ///< the target part's mesh (blend frame) under the placement
  ScaledSource,   ///< a shrinking part: its source mesh under its fold (scaled about its seed) and placement
  ScaledTarget,   ///< a growing part likewise from its target mesh
  Deformed,       ///< an input mesh carried onto the part's skeleton (deform_part_mesh): the placement
                  ///< did not explain the skeleton
  Reconstructed,  ///< reconstruct_part() at the node's local t, under the placement
};
[[nodiscard]] const char* to_string(InBetweenPartMesh how);

struct InBetweenMeshOptions {
  ReconstructOptions reconstruct{};
  /// A part's skeleton counts as its input skeleton under its placement when every control lies
  /// within this fraction of the control-box diagonal (else its mesh is deformed onto it).
  double placement_tolerance = 1e-6;
};

/// One part's mesh in an in-between.
struct InBetweenPartResult {
  TriangleMesh mesh;  ///< V × 3 metres, blend frame (the source's); closed when the inputs are
  InBetweenPartMesh how = InBetweenPartMesh::MovedSource;
};

/// The mesh of part `part` (an index into inbetween.graph.parts) of an in-between. Parts are
/// independent: callers may mesh them on several threads. Pure states (PartPhase::Source /
/// Target) and growing / shrinking parts are their input mesh under InBetween::placement
/// (thickness follows a grown part's growth: the fold scales the whole part about its seed); a
/// blended part in mid-blend is reconstructed: its skeleton is taken back through its placement
/// (the unplaced morph at its local t), reconstruct_part() runs there and the placement moves the
/// result, so a relinking similarity scales the surface with the skeleton.
/// \throw InvalidInput naming the part: the in-between does not fit the plan (node, count, kind),
/// an input mesh is missing, the node was not prepared in `surfaces`, or reconstruct_part() rejects it.
[[nodiscard]] InBetweenPartResult mesh_inbetween_part(const BlendPlan& plan, const BlendSurfaces& surfaces,
                                                      const InBetween& inbetween, std::size_t part,
                                                      const InBetweenMeshOptions& options = {});

/// Every part's mesh of an in-between, in part order (mesh_inbetween_part for each).
[[nodiscard]] std::vector<InBetweenPartResult> mesh_inbetween(const BlendPlan& plan, const BlendSurfaces& surfaces,
                                                              const InBetween& inbetween,
                                                              const InBetweenMeshOptions& options = {});

/// The meshes as one (vertices appended, face indices offset), in order.
[[nodiscard]] TriangleMesh merge_meshes(std::span<const TriangleMesh> meshes);

}  // namespace topomorph
