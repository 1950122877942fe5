// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: structural validation of a graph.
#pragma once

#include <string>
#include <vector>

#include "core/graph/structure_graph.h"

namespace topomorph {

/// The largest magnitude any coordinate of a shape may have (control points, mesh vertices, group
/// generator points and steps), in metres. With |x| ≤ 10⁶ m every derived quantity stays far from
/// overflow: squared distances ≤ 1.2·10¹³ m², areas and volumes of whole shapes ≤ 10¹⁹, sums over
/// millions of samples ≤ 10²⁶ — and no man-made shape is a thousand kilometres across.
inline constexpr double kMaxCoordinate = 1e6;

/// The smallest bounding-box diagonal of a whole shape (metres): below it every control point
/// coincides for practical purposes and the shape has no size to normalise (a micrometre).
inline constexpr double kMinShapeExtent = 1e-6;

/// A part whose control points span less than this (metres, box diagonal) is a point, not a curve
/// or sheet: its tangents and normals are undefined.
inline constexpr double kMinPartExtent = 1e-9;

/// How far a generator's normal or axis may be from unit length (files round to a few digits).
inline constexpr double kUnitTolerance = 1e-3;

/// One problem: `where` names the element ("part 0 'Seat'", "contact 3 'Seat : Leg'", "group 1"),
/// `message` says what is wrong, naming the field ("control point 3", "generator normal").
struct ValidationIssue {
  std::string where;
  std::string message;
  [[nodiscard]] std::string text() const { return where + ": " + message; }
};

/// Which rules validate() applies.
enum class ValidationRules {
  /// What every algorithm needs to run at all (their precondition): ids that resolve, grids that
  /// match their counts, finite numbers, contact coordinates in [0, 1], group membership.
  /// Algorithms survive odd but well-formed graphs (one part, no contacts, a point-like shape).
  Structure,
  /// Structure plus what a shape *file* must satisfy (readers apply these): bounded coordinates,
  /// contacts between parts, shapes and parts with extent, non-empty meshes, well-formed
  /// generators.
  Input,
};

struct ValidateOptions {
  ValidationRules rules = ValidationRules::Input;
};

/// Every problem found, in a stable order (shape, parts, contacts, groups); empty means valid.
/// Structure rules:
/// - shape: at least one part;
/// - parts: non-empty unique ids; non-empty control grids matching their counts; finite control
///   points; a loaded mesh's vertices finite and its faces indexing existing vertices;
/// - contacts: both parts exist and differ; coordinates present, finite, within [0, 1];
/// - groups: ≥ 2 members, each existing, listed once and in no other group.
/// Input rules, in addition:
/// - shape: with two or more parts at least one contact (a structure graph connects its parts;
///   components beyond one are allowed); its control points not all within kMinShapeExtent;
/// - parts: control points within ±kMaxCoordinate and not collapsed to a point (kMinPartExtent);
///   a loaded mesh with vertices and faces, its vertices within ±kMaxCoordinate;
/// - groups: the generator of the group's kind well formed: a reflection's normal and a
///   rotation's axis unit vectors (±kUnitTolerance), a rotation's order ≥ 2, a translation's
///   step non-zero, points and steps finite and within ±kMaxCoordinate (kind Unknown: not read).
[[nodiscard]] std::vector<ValidationIssue> validate(const StructureGraph& graph, const ValidateOptions& options = {});

}  // namespace topomorph
