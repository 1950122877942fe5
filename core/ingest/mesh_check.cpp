// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: part mesh checks.
#include "core/ingest/mesh_check.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace topomorph {

MeshCheck check_mesh(const TriangleMesh& mesh) {
  MeshCheck c;
  c.vertices = mesh.vertices.size();
  c.faces = mesh.faces.size();
  Box3 box;
  for (const Vec3& p : mesh.vertices) {
    if (!p.allFinite())
      ++c.non_finite_vertices;
    else
      box.extend(p);
  }
  if (!box.isEmpty()) c.diagonal = (box.max() - box.min()).norm();
  // Directed edge counts: a closed, consistently oriented manifold uses every edge once each way.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& f : mesh.faces) {
    if (f[0] >= c.vertices || f[1] >= c.vertices || f[2] >= c.vertices) {
      ++c.bad_indices;
      continue;
    }
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &d = mesh.vertices[f[2]];
    const double area = 0.5 * (b - a).cross(d - a).norm();
    if (std::isfinite(area)) c.area += area;
    if (!(area > 0.0) || f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) ++c.degenerate_faces;
    for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    const auto [i, j] = edge;
    if (i == j) continue;
    const auto reverse = directed.find({j, i});
    const int back = reverse == directed.end() ? 0 : reverse->second;
    if (count > 1 || back > 1) {
      if (i < j || reverse == directed.end()) ++c.non_manifold_edges;
    } else if (back == 0) {
      ++c.border_edges;
    }
  }
  return c;
}

std::optional<std::string> unusable_reason(const MeshCheck& c) {
  if (c.vertices == 0) return "has no vertices";
  if (c.faces == 0) return "has no faces (not a surface mesh)";
  if (c.non_finite_vertices > 0) return "has " + std::to_string(c.non_finite_vertices) + " non-finite vertex coordinate(s)";
  if (c.bad_indices > 0) return "has " + std::to_string(c.bad_indices) + " face(s) naming a missing vertex";
  if (!(c.area > 0.0)) return "is degenerate (zero surface area)";
  if (!(c.diagonal > 0.0)) return "is degenerate (all vertices coincide)";
  return std::nullopt;
}

}  // namespace topomorph
