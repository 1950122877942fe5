// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: structural validation of a graph.
#include "core/graph/validate.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace topomorph {
namespace {

std::string part_label(const StructureGraph& g, PartId p) {
  return "part " + std::to_string(p.index()) + " '" + g.parts[p].name + "'";
}

/// "[1e+300, 0, 0]": shortest round-trip-ish form, enough to recognise the value in a message.
std::string vec_text(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.9g, %.9g, %.9g]", v.x(), v.y(), v.z());
  return buf;
}

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

bool within_bound(const Vec3& p) { return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxCoordinate; }

/// The first point that is not finite (or, with `bounded`, out of bounds), once per point list.
void check_points(const std::vector<Vec3>& points, const std::string& where, const std::string& what, bool bounded,
                  std::vector<ValidationIssue>& out) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      out.push_back({where, what + " " + std::to_string(i) + " is not finite"});
      return;
    }
    if (bounded && !within_bound(points[i])) {
      out.push_back({where, what + " " + std::to_string(i) + " " + vec_text(points[i]) + " exceeds the coordinate bound |x| ≤ " +
                                number_text(kMaxCoordinate) + " m"});
      return;
    }
  }
}

void check_part(const StructureGraph& graph, PartId id, bool input, std::vector<ValidationIssue>& out) {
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
  const std::size_t before = out.size();
  check_points(controls, where, "control point", input, out);
  if (input && out.size() == before && !controls.empty()) {
    const Box3 box = bounding_box(controls);
    if (!(box.diagonal().norm() >= kMinPartExtent))
      out.push_back({where, "its " + std::to_string(controls.size()) + " control point(s) coincide at " + vec_text(controls[0]) +
                                ": a " + to_string(part.kind()) + " needs extent (at least " + number_text(kMinPartExtent) +
                                " m)"});
  }
  if (part.mesh) {
    const TriangleMesh& m = *part.mesh;
    const std::string mesh = "mesh '" + part.mesh_path + "'";
    if (input && (m.vertices.empty() || m.faces.empty()))
      out.push_back({where, mesh + " has " + std::to_string(m.vertices.size()) + " vertices and " +
                                std::to_string(m.faces.size()) + " faces: an empty OBJ is no surface"});
    check_points(m.vertices, where, mesh + " vertex", input, out);
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      const auto& face = m.faces[f];
      if (face[0] >= m.vertices.size() || face[1] >= m.vertices.size() || face[2] >= m.vertices.size()) {
        out.push_back({where, mesh + " face " + std::to_string(f) + " indexes a missing vertex"});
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

void check_unit(const Vec3& v, const std::string& where, const std::string& field, std::vector<ValidationIssue>& out) {
  const double length = v.norm();
  if (!v.allFinite() || !(std::abs(length - 1.0) <= kUnitTolerance))
    out.push_back(
        {where, "generator " + field + " " + vec_text(v) + " is not a unit vector (length " + number_text(length) + ")"});
}

void check_bounded(const Vec3& v, const std::string& where, const std::string& field, std::vector<ValidationIssue>& out) {
  if (!within_bound(v))
    out.push_back({where, "generator " + field + " " + vec_text(v) + " is not finite or exceeds the coordinate bound |x| ≤ " +
                              number_text(kMaxCoordinate) + " m"});
}

void check_generator(const SymmetryGroup& g, const std::string& where, std::vector<ValidationIssue>& out) {
  const SymmetryGenerator& gen = g.generator;
  switch (g.kind) {
    case SymmetryKind::Reflection:
      check_unit(gen.normal, where, "normal", out);
      check_bounded(gen.point, where, "point", out);
      break;
    case SymmetryKind::Rotation:
      check_unit(gen.axis, where, "axis", out);
      check_bounded(gen.point, where, "point", out);
      if (gen.order < 2) out.push_back({where, "generator order " + std::to_string(gen.order) + ": a rotation has order ≥ 2"});
      break;
    case SymmetryKind::Translation:
      check_bounded(gen.translation, where, "translation", out);
      if (gen.translation.allFinite() && !(gen.translation.norm() > 0.0))
        out.push_back({where, "generator translation [0, 0, 0]: a translation steps by a non-zero vector"});
      break;
    case SymmetryKind::Unknown:
      break;
  }
}

}  // namespace

std::vector<ValidationIssue> validate(const StructureGraph& graph, const ValidateOptions& options) {
  std::vector<ValidationIssue> out;
  const bool input = options.rules == ValidationRules::Input;
  const std::string shape = "shape '" + graph.name + "'";
  if (graph.parts.empty()) out.push_back({shape, "has no parts"});
  if (input && graph.parts.size() >= 2 && graph.contacts.empty())
    out.push_back({shape, "has " + std::to_string(graph.parts.size()) +
                              " parts but no contacts: a structure graph connects its parts (edges / \"contacts\")"});
  if (input) {
    Box3 box;
    bool finite = true;
    for (const Part& p : graph.parts)
      for (const Vec3& c : p.controls()) {
        finite = finite && within_bound(c);
        box.extend(c);
      }
    if (finite && !box.isEmpty() && !(box.diagonal().norm() >= kMinShapeExtent))
      out.push_back({shape, "every control point lies at " + vec_text(box.min()) + " (extent " +
                                number_text(box.diagonal().norm()) + " m): a shape needs at least " +
                                number_text(kMinShapeExtent) + " m"});
  }

  std::map<std::string, PartId> seen;
  for (PartId id : graph.parts.ids()) {
    const auto [it, inserted] = seen.emplace(graph.parts[id].name, id);
    if (!inserted && !graph.parts[id].name.empty())
      out.push_back({part_label(graph, id), "duplicates the id of part " + std::to_string(it->second.index())});
    check_part(graph, id, input, out);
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
    const std::string where = "group " + std::to_string(gid.index()) +
                              (g.kind == SymmetryKind::Unknown ? "" : std::string(" (") + to_string(g.kind) + ")");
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
    if (input) check_generator(g, where, out);
  }
  return out;
}

}  // namespace topomorph
