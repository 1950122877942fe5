// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one part of a structural graph (thesis §4.4.1).
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/geometry/bspline_curve.h"
#include "core/geometry/bspline_sheet.h"
#include "core/geometry/triangle_mesh.h"

namespace topomorph {

enum class PartKind { Curve, Sheet };

/// The medial abstraction of a part: a closed set of shapes, so a variant, not a hierarchy.
using PartGeometry = std::variant<BSplineCurve, BSplineSheet>;

/// A part: its external name (the file's id, e.g. "LegFrontLeft"), its abstraction, and optionally
/// its surface (mesh path as the file wrote it, the loaded mesh, and samples on it).
struct Part {
  std::string name;
  PartGeometry geometry;
  std::string mesh_path;              ///< as referenced by the file (relative to it); may be empty
  std::optional<TriangleMesh> mesh;   ///< loaded surface, when available
  std::vector<Vec3> surface_samples;  ///< points on the surface (S × 3, metres); may be empty

  [[nodiscard]] PartKind kind() const {
    return std::holds_alternative<BSplineCurve>(geometry) ? PartKind::Curve : PartKind::Sheet;
  }
  [[nodiscard]] bool is_curve() const { return kind() == PartKind::Curve; }
  [[nodiscard]] const BSplineCurve& curve() const { return std::get<BSplineCurve>(geometry); }
  [[nodiscard]] const BSplineSheet& sheet() const { return std::get<BSplineSheet>(geometry); }
  [[nodiscard]] BSplineCurve& curve() { return std::get<BSplineCurve>(geometry); }
  [[nodiscard]] BSplineSheet& sheet() { return std::get<BSplineSheet>(geometry); }

  /// All control points, whatever the kind.
  [[nodiscard]] const std::vector<Vec3>& controls() const;
  [[nodiscard]] std::vector<Vec3>& controls();
  [[nodiscard]] std::size_t control_count() const { return controls().size(); }
  /// Point at a parametric coordinate (curves read u only).
  [[nodiscard]] Vec3 point(double u, double v) const;
  /// Curve length or sheet area (metres / m²).
  [[nodiscard]] double extent() const;
  /// Centre of the abstraction: the point at (0.5, 0.5).
  [[nodiscard]] Vec3 centre() const { return point(0.5, 0.5); }
  /// Uniform parametric samples: e for a curve, e × e (u-major) for a sheet.
  [[nodiscard]] std::vector<Vec3> sample(std::size_t e) const;
  [[nodiscard]] Box3 bounding_box() const;
  /// Applies an affine map to the abstraction, the mesh and the surface samples alike.
  void transform(const Affine3& map);

  bool operator==(const Part&) const = default;
};

[[nodiscard]] const char* to_string(PartKind kind);

}  // namespace topomorph
