// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: indexed triangle meshes.
#include "core/geometry/triangle_mesh.h"

#include <algorithm>
#include <cmath>

namespace topomorph {

double TriangleMesh::area() const {
  double total = 0.0;
  for (const auto& f : faces) total += 0.5 * (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]).norm();
  return total;
}

double TriangleMesh::signed_volume() const {
  double total = 0.0;
  for (const auto& f : faces) total += vertices[f[0]].dot(vertices[f[1]].cross(vertices[f[2]]));
  return total / 6.0;
}

void TriangleMesh::transform(const Affine3& map) {
  for (auto& v : vertices) v = map * v;
}

std::vector<Vec3> sample_surface(const TriangleMesh& mesh, std::size_t count) {
  std::vector<Vec3> out(mesh.vertices);
  std::vector<double> cumulative;
  cumulative.reserve(mesh.faces.size());
  double total = 0.0;
  for (const auto& f : mesh.faces) {
    total += 0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]).norm();
    cumulative.push_back(total);
  }
  if (!(total > 0.0) || count == 0) return out;
  out.reserve(out.size() + count);
  // R2 sequence (Roberts 2018) for the face choice and the barycentric point.
  constexpr double g = 1.32471795724474602596;
  constexpr double a1 = 1.0 / g, a2 = 1.0 / (g * g);
  for (std::size_t i = 0; i < count; ++i) {
    const double k = static_cast<double>(i) + 0.5;
    const double pick = (static_cast<double>(i) + 0.5) / static_cast<double>(count) * total;
    const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), pick);
    const auto& f = mesh.faces[static_cast<std::size_t>(
        std::min<std::ptrdiff_t>(it - cumulative.begin(), static_cast<std::ptrdiff_t>(mesh.faces.size()) - 1))];
    double r1 = std::fmod(0.5 + a1 * k, 1.0);
    double r2 = std::fmod(0.5 + a2 * k, 1.0);
    if (r1 + r2 > 1.0) {
      r1 = 1.0 - r1;
      r2 = 1.0 - r2;
    }
    out.push_back(mesh.vertices[f[0]] + r1 * (mesh.vertices[f[1]] - mesh.vertices[f[0]]) +
                  r2 * (mesh.vertices[f[2]] - mesh.vertices[f[0]]));
  }
  return out;
}

}  // namespace topomorph
