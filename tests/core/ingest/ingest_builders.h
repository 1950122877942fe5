// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: hand-made part meshes for the ingest tests.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/ingest/part_mesh.h"
#include "core/synthetic/plate_mesh.h"
#include "core/synthetic/spline_shapes.h"
#include "core/synthetic/tube_mesh.h"

namespace topomorph::testing {

/// A closed, outward box between two corners (8 vertices, 12 faces), like the authors' leg meshes.
inline TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

/// A tube of `radius` around the straight segment a → b.
inline TriangleMesh rod_mesh(const Vec3& a, const Vec3& b, double radius) {
  return tube_mesh(line_curve(a, b, 4), {.radius = radius});
}

/// A plate of `thickness` over the parallelogram origin + s·du + t·dv.
inline TriangleMesh slab_mesh(const Vec3& origin, const Vec3& du, const Vec3& dv, double thickness) {
  return plate_mesh(flat_sheet(origin, du, dv, 4, 4), {.thickness = thickness});
}

/// A torus-like ring: a tube of `radius` around the circle of radius R about `centre` in the x-z plane.
inline TriangleMesh ring_mesh(const Vec3& centre, double R, double radius) {
  const BSplineCurve circle = curve_through(
      [&](double u) {
        const double a = -std::numbers::pi / 2 + 2 * std::numbers::pi * u;
        return Vec3(centre + R * Vec3(std::cos(a), 0, std::sin(a)));
      },
      24);
  return tube_mesh(circle, {.radius = radius, .rings = 48});
}

/// A closed torus (genus 1): a tube of `radius` around the circle of radius R about `centre` in the
/// x-z plane, `around` × `across` vertices. Its curve skeleton is a cycle.
inline TriangleMesh torus_mesh(const Vec3& centre, double R, double radius, std::uint32_t around = 48,
                               std::uint32_t across = 10) {
  TriangleMesh m;
  for (std::uint32_t i = 0; i < around; ++i)
    for (std::uint32_t j = 0; j < across; ++j) {
      const double a = 2 * std::numbers::pi * i / around, b = 2 * std::numbers::pi * j / across;
      const Vec3 ring(std::cos(a), 0, std::sin(a));
      m.vertices.push_back(centre + (R + radius * std::cos(b)) * ring + radius * std::sin(b) * Vec3::UnitY());
    }
  const auto at = [&](std::uint32_t i, std::uint32_t j) { return (i % around) * across + (j % across); };
  for (std::uint32_t i = 0; i < around; ++i)
    for (std::uint32_t j = 0; j < across; ++j) {
      m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

inline PartMesh named(const std::string& name, TriangleMesh mesh) { return {name, name + ".obj", std::move(mesh)}; }

/// A four-legged table: a 0.8 × 0.5 top at height 0.7 (a sheet) on four rods (curves), legs at the
/// corners, inset by 5 cm. Parts: top, leg_fl, leg_fr, leg_bl, leg_br.
inline std::vector<PartMesh> small_table() {
  const double x = 0.35, y = 0.2, h = 0.7;
  return {named("top", slab_mesh({-0.4, -0.25, h}, {0.8, 0, 0}, {0, 0.5, 0}, 0.04)),
          named("leg_fl", rod_mesh({x, -y, 0}, {x, -y, h}, 0.02)), named("leg_fr", rod_mesh({-x, -y, 0}, {-x, -y, h}, 0.02)),
          named("leg_bl", rod_mesh({x, y, 0}, {x, y, h}, 0.02)), named("leg_br", rod_mesh({-x, y, 0}, {-x, y, h}, 0.02))};
}

}  // namespace topomorph::testing
