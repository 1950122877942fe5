// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: structure transfer (thesis §5.1.3): the source shape's parts, with their meshes,
// deformed onto the target's structure by the GeoTopo deformation.
#pragma once

#include <vector>

#include "core/blend/skeleton_frames.h"
#include "core/geotopo/correspond.h"
#include "core/geotopo/geotopo_options.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

struct StructureTransferOptions {
  GeoTopoOptions geotopo{};       ///< the correspondence; keep_deformed is forced on
  SkeletonFrameOptions frames{};  ///< frames the meshes are carried in (deform_part_mesh)
};

/// Where one part of the result came from.
struct TransferredPart {
  PartId part;    ///< in StructureTransferResult::graph
  PartId source;  ///< the source part whose mesh it carries
  PartId target;  ///< the target part it was fitted to
};

struct StructureTransferResult {
  /// The source's parts deformed onto the target's structure, in the target's frame, each with its
  /// source mesh carried along (Part::mesh; mesh paths and surface samples cleared). Parts keep the
  /// source's names, contacts and groups; a source part fitted to several target parts (a split)
  /// has copies named "<part>[k]", k = 1, 2, … (no contacts, no group), as GeoTopoResult::deformed.
  StructureGraph graph;
  std::vector<TransferredPart> parts;  ///< one per part of `graph`, in part order
  /// Source parts the winning GeoTopo search fitted nowhere (possible only when its backward,
  /// target → source, search won): left out of `graph`, with their contacts and group places.
  std::vector<PartId> dropped;
  /// The correspondence it rests on (its `deformed` graph moved out: empty here).
  GeoTopoResult correspondence;
};

/// Structure transfer (thesis §5.1.3: "applying the same deformation to both the part abstractions
/// and the surfaces they represent"): GeoTopo (correspond()) fits the source's parts onto the
/// target's; every source mesh is carried from its part's skeleton onto its fitted skeleton by
/// deform_part_mesh() (connectivity kept). When the backward search won (GeoTopoResult::reversed:
/// its deformed graph is the *target* fitted onto the source), each target part's fitted copy
/// pairs with the source part it lies on, and that source part's skeleton and mesh are carried
/// from the fitted copy onto the target part — so the transfer always moves the source's meshes
/// onto the target's structure. A shape transferred onto itself keeps its meshes in place.
/// \pre both graphs valid (correspond()) and every source part has a non-empty mesh.
/// \throw InvalidInput naming the shape and part: a source part without a mesh, or what
/// correspond() and deform_part_mesh() reject.
[[nodiscard]] StructureTransferResult transfer_structure(const StructureGraph& source, const StructureGraph& target,
                                                         const StructureTransferOptions& options = {});

}  // namespace topomorph
