// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the measured summary of one shape graph.
#include "core/graph/shape_summary.h"

namespace topomorph {

ShapeSummary summarize(const StructureGraph& graph) {
  ShapeSummary s;
  s.name = graph.name;
  for (const Part& p : graph.parts) {
    PartSummary ps;
    ps.name = p.name;
    ps.kind = p.kind();
    ps.controls = p.is_curve() ? std::to_string(p.control_count())
                               : std::to_string(p.sheet().count_u()) + "x" + std::to_string(p.sheet().count_v());
    ps.extent = p.extent();
    ps.has_mesh = p.mesh.has_value();
    if (p.mesh) {
      ps.mesh_vertices = p.mesh->vertices.size();
      ps.mesh_faces = p.mesh->faces.size();
    }
    (p.is_curve() ? s.curve_count : s.sheet_count) += 1;
    s.parts.push_back(std::move(ps));
  }
  for (const Contact& c : graph.contacts) {
    ContactSummary cs;
    cs.name = c.name;
    cs.part_a = graph.parts[c.a].name;
    cs.part_b = graph.parts[c.b].name;
    cs.kind = c.kind;
    cs.point_a = graph.parts[c.a].point(c.middle_a().u, c.middle_a().v);
    cs.point_b = graph.parts[c.b].point(c.middle_b().u, c.middle_b().v);
    cs.gap = (cs.point_a - cs.point_b).norm();
    s.contacts.push_back(std::move(cs));
  }
  for (const SymmetryGroup& g : graph.groups) {
    GroupSummary gs;
    for (PartId m : g.members) gs.members.push_back(graph.parts[m].name);
    gs.kind = g.kind;
    gs.generator = g.generator;
    s.groups.push_back(std::move(gs));
  }
  s.component_count = graph.connected_components().size();
  s.bounding_box = graph.bounding_box();
  s.height = graph.height();
  return s;
}

}  // namespace topomorph
