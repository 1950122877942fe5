// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the measured summary of one shape graph (what `topomorph info` prints).
#pragma once

#include <string>
#include <vector>

#include "core/graph/structure_graph.h"

namespace topomorph {

struct PartSummary {
  std::string name;
  PartKind kind = PartKind::Curve;
  std::string controls;  ///< "37" for a curve, "4x4" for a sheet
  double extent = 0.0;   ///< curve length (m) or sheet area (m²)
  bool has_mesh = false;
  std::size_t mesh_vertices = 0;
  std::size_t mesh_faces = 0;
};

struct ContactSummary {
  std::string name;
  std::string part_a, part_b;
  ContactKind kind = ContactKind::Point;
  Vec3 point_a = Vec3::Zero();  ///< contact point on part a (middle coordinate), metres
  Vec3 point_b = Vec3::Zero();
  double gap = 0.0;  ///< |point_a - point_b|, metres
};

struct GroupSummary {
  std::vector<std::string> members;
  SymmetryKind kind = SymmetryKind::Unknown;
  SymmetryGenerator generator;
};

struct ShapeSummary {
  std::string name;
  std::vector<PartSummary> parts;
  std::vector<ContactSummary> contacts;
  std::vector<GroupSummary> groups;
  std::size_t curve_count = 0, sheet_count = 0, component_count = 0;
  Box3 bounding_box;
  double height = 0.0;
};

/// Measures every part, contact and group. \pre validate(graph) is empty.
[[nodiscard]] ShapeSummary summarize(const StructureGraph& graph);

}  // namespace topomorph
