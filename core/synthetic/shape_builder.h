// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the assembly step the category generators share — parts with labels, contacts that
// are snapped to coincide, symmetry groups, realism noise, the random turn, and part meshes.
#pragma once

#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/synthetic/generated_shape.h"

namespace topomorph::detail {

/// Builds one GeneratedShape. Parts are added in the exact (symmetric) geometry; finish() then
/// perturbs, snaps contacts, turns, detects groups and meshes. Not thread-safe; one per shape.
class ShapeBuilder {
 public:
  explicit ShapeBuilder(std::string name) { graph_.name = std::move(name); }

  /// A curve part meshed as a tube of `radius` metres; returns its id (named p00, p01, ...).
  /// `end_taper` rounds the tube's ends (TubeMeshOptions::end_taper), for fuselages and nacelles.
  PartId curve(std::string label, BSplineCurve curve, double radius, double end_taper = 0.0);
  /// A sheet part meshed as a plate of `thickness` metres.
  PartId sheet(std::string label, BSplineSheet sheet, double thickness);
  /// The exact geometry of a part added so far (to place the next parts on it).
  [[nodiscard]] const Part& part(PartId id) const { return graph_.parts[id]; }
  [[nodiscard]] Vec3 point(PartId id, double u, double v = 0.0) const { return graph_.parts[id].point(u, v); }

  /// A contact where `moving` touches `fixed` at `on_moving`. In finish(), in the order declared,
  /// the coordinate on `fixed` is the closest point to moving's point, and `moving` is displaced so
  /// its point lands exactly there: the end or edge of a straight curve / flat sheet by a linear
  /// falloff (it stays straight / flat; the opposite end stays put), an interior point by the
  /// least-norm change of the controls under it. Declare a part's own contacts as `moving` before
  /// it serves as `fixed` for others. `line` makes a LINE contact sampled along the moving edge.
  void attach(PartId fixed, PartId moving, PartCoord on_moving, bool line = false);

  /// A symmetry group; finish() detects its generator and checks the detected kind is `expected`.
  void group(std::vector<PartId> members, SymmetryKind expected);

  /// Noise (unless exact), snapping, turn, groups, meshes.
  /// \throw InvalidInput for a negative or non-finite options.noise; and, naming the shape, when a
  /// contact gap survives the snapping, a group is detected as another kind than built, the graph
  /// does not validate or is disconnected (all generator bugs).
  [[nodiscard]] GeneratedShape finish(const ShapeOptions& options, Rng& rng);

 private:
  struct Attachment {
    PartId fixed, moving;
    PartCoord on_moving;
    bool line = false;
  };
  struct PlannedGroup {
    std::vector<PartId> members;
    SymmetryKind expected;
  };
  StructureGraph graph_;
  PartLabels labels_;
  std::vector<double> size_;   // tube radius or plate thickness per part
  std::vector<double> taper_;  // tube end taper per part (0 for sheets)
  std::vector<Attachment> attachments_;
  std::vector<PlannedGroup> groups_;
};

/// Points mirrored in the x = 0 plane (left ↔ right), order kept.
[[nodiscard]] std::vector<Vec3> mirror_x(const std::vector<Vec3>& points);
/// Points mirrored in the y = 0 plane.
[[nodiscard]] std::vector<Vec3> mirror_y(const std::vector<Vec3>& points);
/// A curve or sheet with its controls mapped (order and grid kept).
[[nodiscard]] BSplineCurve mapped_curve(const BSplineCurve& curve, const Affine3& map);
[[nodiscard]] BSplineSheet mapped_sheet(const BSplineSheet& sheet, const Affine3& map);

}  // namespace topomorph::detail
