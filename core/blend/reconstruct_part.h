// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a blended part's mesh on demand (thesis §4.4.5 "Geometry reconstruction", §4.4.8),
// and a mesh carried from one skeleton onto another (structure transfer, thesis §5.1.3).
#pragma once

#include <string_view>
#include <utility>

#include "core/blend/part_surface.h"
#include "core/geometry/triangle_mesh.h"
#include "core/graph/part.h"

namespace topomorph {

/// How the closed surface is made from the rebuilt oriented points.
enum class SurfaceMethod {
  /// An implicit moving-least-squares function of the points on a grid (point_implicit.h), meshed
  /// by CGAL Mesh_3's surface mesher: the default, 20-100 × faster than Poisson at the same
  /// resolution (tests/bench/reconstruction_bench prints both).
  ImplicitMesh,
  /// CGAL's Poisson surface reconstruction meshed by CGAL's Surface_mesher: the thesis' and the
  /// authors' choice (they ran Kazhdan's PoissonRecon at octree depth 7).
  Poisson,
};

/// Options of reconstruct_part(). Lengths are in grid cells: cell = 1.1 × the largest side of the
/// rebuilt points' box / 2^depth (PoissonRecon's octree depth convention), or half the rays' median
/// offset when that is smaller (a part less than four such cells thick keeps its cross-section).
struct ReconstructOptions {
  SurfaceMethod method = SurfaceMethod::ImplicitMesh;
  std::size_t depth = 7;        ///< 1-10; the thesis and the authors' code use 7
  double facet_size = 3.0;      ///< bound on surface Delaunay-ball radii, cells
  double facet_distance = 0.4;  ///< bound on the facet-to-surface distance, cells (the accuracy)
  double facet_angle = 25.0;    ///< lower bound on facet angles, degrees (≤ 30)
  /// Width σ of the implicit's kernel, cells; widened to the estimated sample spacing when the
  /// samples are sparser than that (ImplicitMesh only).
  double smoothing = 1.0;
  /// A part whose skeleton equals an input's up to a translation, at that input's end of its
  /// blend (local t = 0 for the source, 1 for the target; any t for a part with only that input),
  /// is that input's mesh translated (no reconstruction; the thesis: "only parts that are blended
  /// go through mesh reconstruction").
  bool copy_unchanged = true;
  /// At local t = 0 or 1 with a skeleton changed beyond a translation (a part moved by relinking
  /// before or after its own blend), the input's mesh is carried onto the new skeleton by
  /// deform_part_mesh() (connectivity kept) instead of being reconstructed.
  bool deform_at_ends = true;
  double unchanged_tolerance = 1e-9;  ///< of the skeleton's control-box diagonal, for copy_unchanged
};

/// How reconstruct_part() makes a part's mesh.
enum class PartMeshMethod {
  CopySource,    ///< the source mesh translated
  CopyTarget,    ///< the target mesh translated
  DeformSource,  ///< the source mesh carried onto the in-between skeleton (deform_part_mesh)
  DeformTarget,  ///< the target mesh likewise
  Reconstruct,   ///< rays interpolated at local t, rebuilt, surface reconstructed
  Empty,         ///< a grown / shrunk part whose skeleton has no extent: no surface
};

/// The decision reconstruct_part() takes (exposed so callers and tests can see it).
struct PartMeshPlan {
  PartMeshMethod method = PartMeshMethod::Reconstruct;
  Vec3 translation = Vec3::Zero();  ///< Copy*: added to every vertex
  /// Reconstruct with one input only: the offsets' scale, the in-between skeleton's extent over
  /// that input's (curve length, √ sheet area), capped at 1 — a growing part thickens as it grows.
  double thickness_scale = 1.0;
};

/// The plan for one in-between (see ReconstructOptions and PartMeshPlan).
/// \throw InvalidInput naming the part: the in-between skeleton's kind or control grid differs from
/// the pair's, a control is not finite, or local_t is outside [0, 1] or not finite.
[[nodiscard]] PartMeshPlan plan_part_mesh(const PartSurfacePair& pair, const PartGeometry& inbetween, double local_t,
                                          const ReconstructOptions& options = {});

/// The mesh of a blended part at one in-between (thesis §4.4.5; the authors' Synthesizer): each
/// ray's offsets and normal directions are interpolated with the part's local t (linearly; normals
/// by normalised linear blend of their local directions, where the code lerped spherical angles),
/// the points are rebuilt in the in-between skeleton's frames (curve frames twisted to follow the
/// inputs' in proportion to t), a normal facing more than 90° from its ray is replaced by the ray
/// (as the code does), and a closed surface is reconstructed (options.method). Parts unchanged up
/// to a translation are moved copies, parts at an end of their blend are deformed copies
/// (ReconstructOptions). A part with one input (grown: no source mesh; shrunk: no target mesh)
/// rebuilds that input's rays with offsets × PartMeshPlan::thickness_scale, so its thickness
/// follows its growth and it has no surface at zero extent.
/// Returns a closed, consistently outward-oriented mesh (every edge in exactly two faces), or an
/// empty one (PartMeshMethod::Empty). Deterministic: the same input gives the same bytes on any
/// thread. Cost at the defaults: ~10-100 ms per part on one core (bench: reconstruction_bench).
/// \throw InvalidInput as plan_part_mesh().
[[nodiscard]] TriangleMesh reconstruct_part(const PartSurfacePair& pair, const PartGeometry& inbetween, double local_t,
                                            const ReconstructOptions& options = {});

/// The rebuilt oriented points reconstruct_part() meshes (N × 3 each, metres; unit outward
/// normals), for inspection and for other surface methods. Empty for a plan other than Reconstruct.
struct RebuiltPoints {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
  double spacing = 0.0;        ///< estimated sample spacing on the in-between surface, metres
  double median_offset = 0.0;  ///< median |offset| of the rebuilt rays (radius / half thickness), metres
};
[[nodiscard]] RebuiltPoints rebuild_points(const PartSurfacePair& pair, const PartGeometry& inbetween, double local_t,
                                           double thickness_scale = 1.0);

/// Carries a mesh from one skeleton onto another with its connectivity (structure transfer, thesis
/// §5.1.3): every vertex is encoded in the old skeleton's frames (closest skeleton point, local
/// coordinates there) and decoded at the same parameters in the new skeleton's frames (its curve
/// frames twisted to follow the old ones). old == new returns the mesh to rounding. When one of two
/// sheets is collapsed onto a curve (a sheet fitted to a curve by GeoTopo: all its rows alike),
/// both are read as their rows through the middle of the other direction, so the mesh is carried
/// along that curve. mesh: V × 3 metres; faces are copied.
/// \throw InvalidInput naming `part_name`: kinds or control grids differ, a control or vertex is
/// not finite, the mesh is empty or has a face index out of range.
[[nodiscard]] TriangleMesh deform_part_mesh(const TriangleMesh& mesh, const PartGeometry& old_skeleton,
                                            const PartGeometry& new_skeleton, std::string_view part_name = {},
                                            const SkeletonFrameOptions& frames = {});

/// The skeletons deform_part_mesh() and deform_points() carry geometry between: old and new as
/// given, except that when one of two sheets is collapsed onto a curve (all its rows along one
/// direction alike, the new one tested first) both become their rows through the middle of the
/// collapsed direction (curves). \pre old and new are the same kind with the same control grid
[[nodiscard]] std::pair<PartGeometry, PartGeometry> deformation_skeletons(const PartGeometry& old_skeleton,
                                                                          const PartGeometry& new_skeleton);

/// The same map applied to points (N × 3, metres), e.g. a part's own control points.
/// \throw InvalidInput naming `part_name`: as deform_part_mesh(), or a non-finite point.
[[nodiscard]] std::vector<Vec3> deform_points(const std::vector<Vec3>& points, const PartGeometry& old_skeleton,
                                              const PartGeometry& new_skeleton, std::string_view part_name = {},
                                              const SkeletonFrameOptions& frames = {});

}  // namespace topomorph
