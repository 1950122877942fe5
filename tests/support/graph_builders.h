// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: small named graphs built in code (pmp's helpers.h, geometry-central's fixtures).
#pragma once

#include <string>
#include <vector>

#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"

namespace topomorph::testing {

/// Straight curve of `controls` evenly spaced control points from a to b.
[[nodiscard]] BSplineCurve line_curve(const Vec3& a, const Vec3& b, std::size_t controls = 8);
/// Flat sheet over the parallelogram origin + s·du + t·dv, n × n controls.
[[nodiscard]] BSplineSheet flat_sheet(const Vec3& origin, const Vec3& du, const Vec3& dv, std::size_t n = 4);

/// Builds graphs by name; add_* return the new id.
class GraphBuilder {
 public:
  explicit GraphBuilder(std::string name) { graph_.name = std::move(name); }
  PartId add_curve(const std::string& name, BSplineCurve curve);
  PartId add_sheet(const std::string& name, BSplineSheet sheet);
  /// Contact between parts at coordinates (ua, va) on a and (ub, vb) on b.
  ContactId add_contact(const std::string& a, const std::string& b, PartCoord on_a, PartCoord on_b);
  /// A group of the named parts; kind and generator detected from geometry.
  GroupId add_group(const std::vector<std::string>& members);
  [[nodiscard]] StructureGraph build() const { return graph_; }

 private:
  StructureGraph graph_;
};

/// A table: a 1.2 × 0.8 m sheet top at 0.75 m and four legs (a rotation group), all in contact.
[[nodiscard]] StructureGraph simple_table();
/// A chair: seat sheet, back sheet, four legs (rotation group), two back posts (reflection group).
[[nodiscard]] StructureGraph simple_chair();
/// simple_chair() onto simple_table(): seat → top and the four legs in order; the back and its posts
/// stay unmatched (they shrink in a blend).
[[nodiscard]] Correspondence chair_to_table_correspondence(const StructureGraph& chair, const StructureGraph& table);
/// Two parts with no contact between them.
[[nodiscard]] StructureGraph disconnected_graph();
/// One curve and nothing else.
[[nodiscard]] StructureGraph single_part_graph();

}  // namespace topomorph::testing
