// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: part surfaces for pictures.
#include "core/render/part_surface.h"

#include <cmath>
#include <numbers>

#include "core/common/errors.h"
#include "core/geometry/frames.h"

namespace topomorph {
namespace {

using Face = std::array<std::uint32_t, 3>;

TriangleMesh tube(const BSplineCurve& curve, const PartSurfaceOptions& o) {
  const std::size_t rings = o.curve_segments + 1;
  const std::size_t sides = o.tube_sides;
  const std::vector<Vec3> centres = curve.sample(rings);
  // Tangents from neighbouring samples (central differences): robust where the derivative vanishes
  // at a clamped end with coincident controls.
  std::vector<Vec3> tangents(rings);
  for (std::size_t i = 0; i < rings; ++i) {
    const Vec3 d = centres[std::min(i + 1, rings - 1)] - centres[i == 0 ? 0 : i - 1];
    tangents[i] = d.norm() > 1e-12 ? Vec3(d.normalized()) : (i > 0 ? tangents[i - 1] : Vec3(curve.derivative(0.0)));
  }
  if (tangents[0].norm() < 1e-12) tangents[0] = Vec3::UnitZ();
  for (auto& t : tangents)
    if (t.norm() < 1e-12) t = tangents[0];
  for (auto& t : tangents) t.normalize();

  TriangleMesh mesh;
  mesh.vertices.reserve(rings * sides + 2);
  // Parallel transport: each ring's normal is the previous one with its tangential part removed.
  Vec3 normal = any_perpendicular(tangents[0]);
  for (std::size_t i = 0; i < rings; ++i) {
    Vec3 n = normal - normal.dot(tangents[i]) * tangents[i];
    normal = n.norm() > 1e-9 ? Vec3(n.normalized()) : any_perpendicular(tangents[i]);
    const Vec3 binormal = tangents[i].cross(normal);
    for (std::size_t k = 0; k < sides; ++k) {
      const double a = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(sides);
      mesh.vertices.push_back(centres[i] + o.tube_radius * (std::cos(a) * normal + std::sin(a) * binormal));
    }
  }
  const auto at = [sides](std::size_t ring, std::size_t k) { return static_cast<std::uint32_t>(ring * sides + k % sides); };
  for (std::size_t i = 0; i + 1 < rings; ++i)
    for (std::size_t k = 0; k < sides; ++k) {
      mesh.faces.push_back(Face{at(i, k), at(i, k + 1), at(i + 1, k + 1)});
      mesh.faces.push_back(Face{at(i, k), at(i + 1, k + 1), at(i + 1, k)});
    }
  const auto first_cap = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.push_back(centres.front());
  mesh.vertices.push_back(centres.back());
  for (std::size_t k = 0; k < sides; ++k) {
    mesh.faces.push_back(Face{first_cap, at(0, k + 1), at(0, k)});
    mesh.faces.push_back(Face{first_cap + 1, at(rings - 1, k), at(rings - 1, k + 1)});
  }
  return mesh;
}

TriangleMesh plate(const BSplineSheet& sheet, const PartSurfaceOptions& o) {
  const std::size_t e = o.sheet_samples;
  TriangleMesh mesh;
  mesh.vertices = sheet.sample(e);  // u-major: index i * e + j
  const auto at = [e](std::size_t i, std::size_t j) { return static_cast<std::uint32_t>(i * e + j); };
  for (std::size_t i = 0; i + 1 < e; ++i)
    for (std::size_t j = 0; j + 1 < e; ++j) {
      mesh.faces.push_back(Face{at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.faces.push_back(Face{at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return mesh;
}

}  // namespace

TriangleMesh part_surface(const Part& part, const PartSurfaceOptions& options) {
  TOPOMORPH_CHECK(options.tube_radius > 0.0 && std::isfinite(options.tube_radius),
                  "part_surface: tube_radius must be positive and finite");
  TOPOMORPH_CHECK(options.tube_sides >= 3, "part_surface: tube_sides must be >= 3");
  TOPOMORPH_CHECK(options.curve_segments >= 1, "part_surface: curve_segments must be >= 1");
  TOPOMORPH_CHECK(options.sheet_samples >= 2, "part_surface: sheet_samples must be >= 2");
  if (options.use_meshes && part.mesh && !part.mesh->faces.empty()) return *part.mesh;
  return part.is_curve() ? tube(part.curve(), options) : plate(part.sheet(), options);
}

}  // namespace topomorph
