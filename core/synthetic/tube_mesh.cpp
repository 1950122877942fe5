// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a closed tube swept around a curve.
#include "core/synthetic/tube_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/common/errors.h"
#include "core/geometry/frames.h"

namespace topomorph {
namespace {

// Unit tangent at u; on a degenerate stretch (zero derivative, e.g. repeated controls) the chord to
// a nearby parameter stands in, so frames stay defined.
Vec3 tangent_at(const BSplineCurve& curve, double u) {
  Vec3 t = curve.derivative(u);
  if (t.norm() > 1e-12) return t.normalized();
  const double h = 1e-3;
  t = curve.point(std::min(1.0, u + h)) - curve.point(std::max(0.0, u - h));
  return t.norm() > 1e-15 ? Vec3(t.normalized()) : Vec3(Vec3::UnitZ());
}

void flip_if_inward(TriangleMesh& mesh) {
  if (mesh.signed_volume() < 0.0)
    for (auto& f : mesh.faces) std::swap(f[1], f[2]);
}

}  // namespace

TriangleMesh tube_mesh(const BSplineCurve& curve, const TubeMeshOptions& options) {
  TOPOMORPH_CHECK(options.radius > 0.0, "tube_mesh: radius must be positive");
  TOPOMORPH_CHECK(options.sides >= 3, "tube_mesh: needs at least 3 sides");
  TOPOMORPH_CHECK(options.rings == 0 || options.rings >= 2, "tube_mesh: needs at least 2 rings");
  TOPOMORPH_CHECK(options.end_taper >= 0.0 && options.end_taper <= 0.5, "tube_mesh: end_taper must lie in [0, 0.5]");
  TOPOMORPH_CHECK(options.end_ratio > 0.0 && options.end_ratio <= 1.0, "tube_mesh: end_ratio must lie in (0, 1]");
  TOPOMORPH_CHECK(curve.control_count() >= 1, "tube_mesh: empty curve");
  std::size_t rings = options.rings;
  if (rings == 0) {
    // About one ring per 3 radii of length, for round-looking bends without huge files.
    const double length = curve.length();
    rings = std::clamp<std::size_t>(static_cast<std::size_t>(length / (3.0 * options.radius)) + 2, 8, 48);
  }
  const std::size_t sides = options.sides;
  TriangleMesh mesh;
  mesh.vertices.reserve(rings * sides + 2);

  // Parallel transport: each ring's normal is the previous one projected off the new tangent, so
  // the tube does not twist where the Frenet frame would flip.
  Vec3 normal = any_perpendicular(tangent_at(curve, 0.0));
  std::vector<Vec3> centres;
  for (std::size_t k = 0; k < rings; ++k) {
    const double u = static_cast<double>(k) / static_cast<double>(rings - 1);
    const Vec3 t = tangent_at(curve, u);
    const CurveFrame f = frame_from_tangent(t, normal);
    normal = f.normal;
    const Vec3 c = curve.point(u);
    centres.push_back(c);
    double radius = options.radius;
    if (const double d = std::min(u, 1.0 - u); d < options.end_taper) {
      const double s = 1.0 - d / options.end_taper;  // 1 at the end, 0 where the taper starts
      radius *= options.end_ratio + (1.0 - options.end_ratio) * std::sqrt(std::max(0.0, 1.0 - s * s));
    }
    for (std::size_t s = 0; s < sides; ++s) {
      const double a = 2.0 * std::numbers::pi * static_cast<double>(s) / static_cast<double>(sides);
      mesh.vertices.push_back(c + radius * (std::cos(a) * f.normal + std::sin(a) * f.binormal));
    }
  }
  const auto ring = [&](std::size_t k, std::size_t s) { return static_cast<std::uint32_t>(k * sides + s % sides); };
  for (std::size_t k = 0; k + 1 < rings; ++k)
    for (std::size_t s = 0; s < sides; ++s) {
      mesh.faces.push_back({ring(k, s), ring(k + 1, s), ring(k + 1, s + 1)});
      mesh.faces.push_back({ring(k, s), ring(k + 1, s + 1), ring(k, s + 1)});
    }
  const auto start = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.push_back(centres.front());
  const auto end = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.push_back(centres.back());
  for (std::size_t s = 0; s < sides; ++s) {
    // Each cap reverses the side faces' boundary half-edges on its ring.
    mesh.faces.push_back({start, ring(0, s), ring(0, s + 1)});
    mesh.faces.push_back({end, ring(rings - 1, s + 1), ring(rings - 1, s)});
  }
  flip_if_inward(mesh);
  return mesh;
}

}  // namespace topomorph
