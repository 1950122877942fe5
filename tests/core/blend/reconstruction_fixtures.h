// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: shared helpers of the reconstruction tests and its benchmark — mesh measures
// and part pairs in one common parametrisation taken from a GeoTopo correspondence.
#pragma once

#include <string>
#include <vector>

#include "core/geometry/triangle_mesh.h"
#include "core/graph/structure_graph.h"

namespace topomorph::testing {

/// Why a mesh is not closed and consistently oriented (every undirected edge in exactly two faces,
/// each directed edge in exactly one, no degenerate face index), or "" when it is.
[[nodiscard]] std::string closed_oriented_problem(const TriangleMesh& mesh);

/// Symmetric mean surface distance (metres): the mean over `samples` area samples of each mesh of
/// the distance to the other mesh, averaged over both directions.
[[nodiscard]] double mean_surface_distance(const TriangleMesh& a, const TriangleMesh& b, std::size_t samples = 2000);

/// Diagonal of a mesh's bounding box (metres).
[[nodiscard]] double diagonal(const TriangleMesh& mesh);

/// One blended part pair as blending would hand it over, in the source's frame: skeletons in one
/// common parametrisation (same kind, same control count, ends / corners paired), the two meshes.
struct PartPairCase {
  std::string name;     ///< "<source part>-><target part>"
  PartGeometry source;  ///< skeleton on the source side
  PartGeometry target;  ///< skeleton on the target side, same layout
  TriangleMesh source_mesh;
  TriangleMesh target_mesh;  ///< moved into the source's frame
  bool converted = false;    ///< a sheet matched to a curve (its mesh encoded around a curve)
};

/// The part pairs of a GeoTopo correspondence of `source` onto `target` (correspond() with default
/// options): each part of the winning search's deformed graph (split copies included) against the
/// part it was fitted to, the target side moved into the source's frame by the alignment GeoTopo
/// found (both shapes at the source's height, the target turned as the winning search turned it).
/// A sheet fitted to a curve (collapsed) becomes two curves (its middle rows). Both graphs need
/// meshes on every part.
[[nodiscard]] std::vector<PartPairCase> matched_part_pairs(const StructureGraph& source, const StructureGraph& target);

/// A closed, outward-oriented box (8 vertices, 12 faces), like the authors' leg meshes.
[[nodiscard]] TriangleMesh box_mesh(const Box3& box);

}  // namespace topomorph::testing
