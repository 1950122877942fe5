// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the surfaces of one blended part pair, encoded once in their skeletons' frames
// (thesis §4.4.5 "Geometry reconstruction"; ORIGINAL-CODE-FACTS §3.6, the authors' Synthesizer).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/blend/skeleton_frames.h"
#include "core/geometry/triangle_mesh.h"
#include "core/graph/part.h"

namespace topomorph {

/// Sampling of the two meshes of a part pair. Defaults bound one pair's encoding to
/// 2 × 12 000 rays × 72 bytes ≈ 1.7 MB (plus copies of the two meshes).
struct PartSurfaceOptions {
  /// Sampling density follows the reconstruction resolution: one area sample per
  /// (sample_spacing · cell)² of surface, cell = 1.1 × the largest side of the mesh's box / 2^depth
  /// (PoissonRecon's octree depth; the thesis and the authors' code reconstruct at depth 7), or
  /// half the mesh's median distance to its skeleton when that is smaller (a part less than four
  /// depth cells thick: spokes, thin plates).
  std::size_t depth = 7;
  double sample_spacing = 1.0;  ///< in cells (> 0)
  /// Samples per mesh (its vertices, then area-proportional points from sample_surface()), at
  /// least this many when the mesh is small and at most max_samples when it is large: the memory
  /// bound. Vertices beyond max_vertex_samples are taken at an even stride.
  std::size_t min_samples = 512;
  std::size_t max_samples = 12000;
  std::size_t max_vertex_samples = 4000;
  SkeletonFrameOptions frames;
};

/// Which input a quantity belongs to.
enum class PairSide : std::uint8_t { Source = 0, Target = 1 };

/// One sample as a ray from the skeleton (the authors' "ParameterCoord"): its skeleton parameters,
/// direction in the local frame there, and per side the distance along the ray to that side's
/// mesh and the surface normal there. Both sides share (u, v) and the local direction; each side
/// reads them in its own skeleton's frames.
struct EncodedRay {
  double u = 0.0;
  double v = 0.0;                    ///< 0 for curves
  std::array<float, 3> direction{};  ///< unit, local frame coordinates
  /// [side]: signed distance along the ray from that side's skeleton point to its mesh, metres.
  /// The sampled side's is the sample's own distance; the other side's is the first hit of the
  /// ray on that mesh (negative: the mesh is only hit behind the ray origin, the skeleton lying
  /// outside it there).
  std::array<double, 2> offset{};
  std::array<std::array<float, 3>, 2> normal{};  ///< [side]: unit outward normal, local frame of that side
  PairSide sampled = PairSide::Source;           ///< the mesh the sample was taken on
};

/// Counts of one preparation.
struct PartSurfaceStats {
  std::array<std::size_t, 2> samples{};       ///< [side]: rays sampled on that side's mesh
  std::array<std::size_t, 2> area_samples{};  ///< [side]: of which area-proportional (not vertices)
  std::array<double, 2> area{};               ///< [side]: mesh area, m² (0 when absent)
  std::array<double, 2> extent{};             ///< [side]: skeleton length (curve) or √area (sheet), metres
  std::size_t backward_hits = 0;              ///< rays that met the other mesh only behind their origin
  /// Rays that met the other mesh in neither direction: they keep their own side's offset and
  /// normal there (a fallback; the skeletons did not lie in or near their meshes).
  std::size_t misses = 0;
};

/// A part pair's surfaces encoded once, for reconstruct_part() at any in-between. Immutable after
/// prepare_part_surface(); safe to read from many threads at once.
class PartSurfacePair {
 public:
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] PartKind kind() const { return frames_[0].kind(); }
  [[nodiscard]] const PartGeometry& skeleton(PairSide side) const { return skeletons_[index(side)]; }
  /// The side's mesh (as given), or nullptr when that side has none (grown / shrunk part).
  [[nodiscard]] const TriangleMesh* mesh(PairSide side) const {
    const auto& m = meshes_[index(side)];
    return m ? &*m : nullptr;
  }
  [[nodiscard]] bool has_mesh(PairSide side) const { return meshes_[index(side)].has_value(); }
  [[nodiscard]] const SkeletonFrames& frames(PairSide side) const { return frames_[index(side)]; }
  [[nodiscard]] const std::vector<EncodedRay>& rays() const { return rays_; }
  [[nodiscard]] const PartSurfaceStats& stats() const { return stats_; }
  [[nodiscard]] const PartSurfaceOptions& options() const { return options_; }
  /// Bytes held (rays, meshes, frames): the memory a prepared pair keeps.
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  static std::size_t index(PairSide side) { return static_cast<std::size_t>(side); }
  friend PartSurfacePair prepare_part_surface(std::string_view, const PartGeometry&, const TriangleMesh*, const PartGeometry&,
                                              const TriangleMesh*, const PartSurfaceOptions&);
  std::string name_;
  std::array<PartGeometry, 2> skeletons_;
  std::array<std::optional<TriangleMesh>, 2> meshes_;
  std::array<SkeletonFrames, 2> frames_;
  std::vector<EncodedRay> rays_;
  PartSurfaceStats stats_;
  PartSurfaceOptions options_;
};

/// Encodes the surfaces of one blended part pair (thesis §4.4.5; the code's Synthesizer,
/// ORIGINAL-CODE-FACTS §3.6): each present mesh is sampled (its vertices plus area-proportional
/// points, deterministic: sample_surface()); each sample becomes a ray in the local frame of its
/// own skeleton at the closest skeleton point (curves: rotation-minimising frames, the target's
/// twisted to follow the source's; sheets: tangent / normal frames); every ray is then cast from
/// the other skeleton's frame at the same (u, v) against the other mesh (CGAL AABB tree), giving
/// an offset and a normal on both meshes.
/// The skeletons are the pair in one common parametrisation, as blending provides them: the same
/// kind and control count (sheets: the same grid), oriented alike (curve ends, sheet corners
/// paired). A sheet matched to a curve arrives as two curves; its mesh is then encoded around the
/// curve like any other. Either mesh may be absent (a grown part has no source mesh, a shrunk
/// part no target mesh), not both. `part_name` names the part in errors.
/// Work: O(samples × (frame samples + log faces)); a 12-24-part pair prepares in tens of ms per part.
/// \throw InvalidInput naming the part: kinds or control counts differ, a skeleton control is not
/// finite, no mesh given, a given mesh is empty, has a non-finite vertex, a face index out of
/// range, or no area.
[[nodiscard]] PartSurfacePair prepare_part_surface(std::string_view part_name, const PartGeometry& source_skeleton,
                                                   const TriangleMesh* source_mesh, const PartGeometry& target_skeleton,
                                                   const TriangleMesh* target_mesh, const PartSurfaceOptions& options = {});

/// Curve length or √(sheet area) of a skeleton, metres: the size a grown or shrunk part's
/// thickness follows.
[[nodiscard]] double skeleton_extent(const PartGeometry& skeleton);

/// Throws InvalidInput naming `part_name` unless both skeletons have the same kind and control
/// grid and finite controls. `what_a` / `what_b` name the two in the message ("source", "in-between").
void check_same_skeleton_layout(std::string_view part_name, const PartGeometry& a, std::string_view what_a, const PartGeometry& b,
                                std::string_view what_b);

}  // namespace topomorph
