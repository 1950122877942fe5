// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: structural validation of a graph.
#include "core/graph/validate.h"

#include <cmath>
#include <map>

namespace topomorph {
namespace {

std::string part_label(const StructureGraph& g, PartId p) {
  return "part " + std::to_string(p.index()) + " '" + g.parts[p].name + "'";
}

void check_part(const StructureGraph& graph, PartId id, std::vector<ValidationIssue>& out) {
  const Part& part = graph.parts[id];
  const std::string where = part_label(graph, id);
  if (part.name.empty()) out.push_back({where, "has an empty id"});
  const auto& controls = part.controls();
  if (controls.empty()) out.push_back({where, "has an empty control grid"});
  if (!part.is_curve()) {
    const BSplineSheet& s = part.sheet();
    if (s.count_u() * s.count_v() != controls.size())
      out.push_back({where, "sheet grid " + std::to_string(s.count_u()) + "x" + std::to_string(s.count_v()) +
                                " does not match its " + std::to_string(controls.size()) + " control points"});
  }
  for (std::size_t i = 0; i < controls.size(); ++i) {
    if (!controls[i].allFinite()) {
      out.push_back({where, "control point " + std::to_string(i) + " is not finite"});
      break;
    }
  }
  if (part.mesh) {
    const TriangleMesh& m = *part.mesh;
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      if (!m.vertices[i].allFinite()) {
        out.push_back({where, "mesh vertex " + std::to_string(i) + " is not finite"});
        break;
      }
    }
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      const auto& face = m.faces[f];
      if (face[0] >= m.vertices.size() || face[1] >= m.vertices.size() || face[2] >= m.vertices.size()) {
        out.push_back({where, "mesh face " + std::to_string(f) + " indexes a missing vertex"});
        break;
      }
    }
  }
}

void check_coords(const std::vector<PartCoord>& coords, const std::string& where, const std::string& side,
                  std::vector<ValidationIssue>& out) {
  if (coords.empty()) out.push_back({where, "has no coordinates on " + side});
  for (const PartCoord& c : coords) {
    if (!std::isfinite(c.u) || !std::isfinite(c.v)) {
      out.push_back({where, "has a non-finite coordinate on " + side});
      return;
    }
    // A small tolerance: the original files carry values like 1.00000012 from float round-off.
    if (c.u < -1e-6 || c.u > 1 + 1e-6 || c.v < -1e-6 || c.v > 1 + 1e-6) {
      out.push_back({where, "has a coordinate outside [0,1] on " + side});
      return;
    }
  }
}

}  // namespace

std::vector<ValidationIssue> validate(const StructureGraph& graph) {
  std::vector<ValidationIssue> out;
  if (graph.parts.empty()) out.push_back({"shape '" + graph.name + "'", "has no parts"});

  std::map<std::string, PartId> seen;
  for (PartId id : graph.parts.ids()) {
    const auto [it, inserted] = seen.emplace(graph.parts[id].name, id);
    if (!inserted && !graph.parts[id].name.empty())
      out.push_back({part_label(graph, id), "duplicates the id of part " + std::to_string(it->second.index())});
    check_part(graph, id, out);
  }

  for (ContactId cid : graph.contacts.ids()) {
    const Contact& c = graph.contacts[cid];
    const std::string where = "contact " + std::to_string(cid.index()) + " '" + c.name + "'";
    const bool a_ok = graph.parts.contains(c.a), b_ok = graph.parts.contains(c.b);
    if (!a_ok) out.push_back({where, "names a missing part (index " + std::to_string(c.a.value) + ")"});
    if (!b_ok) out.push_back({where, "names a missing part (index " + std::to_string(c.b.value) + ")"});
    if (a_ok && b_ok && c.a == c.b) out.push_back({where, "joins " + part_label(graph, c.a) + " to itself"});
    const std::string side_a = a_ok ? "'" + graph.parts[c.a].name + "'" : "its first part";
    const std::string side_b = b_ok ? "'" + graph.parts[c.b].name + "'" : "its second part";
    check_coords(c.coords_a, where, side_a, out);
    check_coords(c.coords_b, where, side_b, out);
  }

  std::map<PartId, GroupId> owner;
  for (GroupId gid : graph.groups.ids()) {
    const SymmetryGroup& g = graph.groups[gid];
    const std::string where = "group " + std::to_string(gid.index());
    if (g.members.size() < 2)
      out.push_back({where, "has " + std::to_string(g.members.size()) + " member(s); a symmetry group needs at least 2"});
    std::map<PartId, int> count;
    for (PartId p : g.members) {
      if (!graph.parts.contains(p)) {
        out.push_back({where, "names a missing part (index " + std::to_string(p.value) + ")"});
        continue;
      }
      if (++count[p] == 2) out.push_back({where, "lists " + part_label(graph, p) + " twice"});
      const auto [it, inserted] = owner.emplace(p, gid);
      if (!inserted && it->second != gid)
        out.push_back({where, "takes " + part_label(graph, p) + ", already in group " + std::to_string(it->second.index())});
    }
  }
  return out;
}

}  // namespace topomorph
