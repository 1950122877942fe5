// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a closed plate thickened around a sheet.
#include "core/synthetic/plate_mesh.h"

#include <algorithm>
#include <cmath>

#include "core/common/errors.h"

namespace topomorph {
namespace {

std::size_t auto_samples(double length, double thickness) {
  return std::clamp<std::size_t>(static_cast<std::size_t>(length / std::max(4.0 * thickness, 1e-9)) + 2, 4, 24);
}

}  // namespace

TriangleMesh plate_mesh(const BSplineSheet& sheet, const PlateMeshOptions& options) {
  TOPOMORPH_CHECK(options.thickness > 0.0, "plate_mesh: thickness must be positive");
  TOPOMORPH_CHECK(options.samples_u == 0 || options.samples_u >= 2, "plate_mesh: needs at least 2 samples along u");
  TOPOMORPH_CHECK(options.samples_v == 0 || options.samples_v >= 2, "plate_mesh: needs at least 2 samples along v");
  TOPOMORPH_CHECK(sheet.control_count() >= 1, "plate_mesh: empty sheet");
  const std::size_t su =
      options.samples_u ? options.samples_u : auto_samples((sheet.point(1, 0.5) - sheet.point(0, 0.5)).norm(), options.thickness);
  const std::size_t sv =
      options.samples_v ? options.samples_v : auto_samples((sheet.point(0.5, 1) - sheet.point(0.5, 0)).norm(), options.thickness);
  // The mean normal stands in where a sample's tangents are degenerate (collapsed corners).
  Vec3 mean = Vec3::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const SheetFrame f = sheet.frame(0.25 + 0.25 * i, 0.25 + 0.25 * j);
      mean += f.du.cross(f.dv);
    }
  mean = mean.norm() > 1e-300 ? Vec3(mean.normalized()) : Vec3(Vec3::UnitZ());

  TriangleMesh mesh;
  mesh.vertices.resize(2 * su * sv);
  const double half = 0.5 * options.thickness;
  for (std::size_t i = 0; i < su; ++i)
    for (std::size_t j = 0; j < sv; ++j) {
      const double u = static_cast<double>(i) / static_cast<double>(su - 1),
                   v = static_cast<double>(j) / static_cast<double>(sv - 1);
      const SheetFrame f = sheet.frame(u, v);
      Vec3 n = f.du.cross(f.dv);
      n = n.norm() > 1e-12 * std::max(1.0, f.du.norm() * f.dv.norm()) ? Vec3(n.normalized()) : mean;
      const Vec3 p = sheet.point(u, v);
      mesh.vertices[i * sv + j] = p + half * n;            // top (along du × dv)
      mesh.vertices[su * sv + i * sv + j] = p - half * n;  // bottom
    }
  const auto top = [&](std::size_t i, std::size_t j) { return static_cast<std::uint32_t>(i * sv + j); };
  const auto bottom = [&](std::size_t i, std::size_t j) { return static_cast<std::uint32_t>(su * sv + i * sv + j); };
  for (std::size_t i = 0; i + 1 < su; ++i)
    for (std::size_t j = 0; j + 1 < sv; ++j) {
      // Counter-clockwise in (i, j), so the top faces point along du × dv; the bottom is reversed.
      mesh.faces.push_back({top(i, j), top(i + 1, j), top(i + 1, j + 1)});
      mesh.faces.push_back({top(i, j), top(i + 1, j + 1), top(i, j + 1)});
      mesh.faces.push_back({bottom(i, j), bottom(i + 1, j + 1), bottom(i + 1, j)});
      mesh.faces.push_back({bottom(i, j), bottom(i, j + 1), bottom(i + 1, j + 1)});
    }
  // The boundary loop counter-clockwise in (i, j); each side quad carries the reverse of the top's
  // boundary half-edge a → b, and the bottom's a → b.
  std::vector<std::pair<std::size_t, std::size_t>> loop;
  for (std::size_t i = 0; i + 1 < su; ++i) loop.emplace_back(i, 0);
  for (std::size_t j = 0; j + 1 < sv; ++j) loop.emplace_back(su - 1, j);
  for (std::size_t i = su - 1; i > 0; --i) loop.emplace_back(i, sv - 1);
  for (std::size_t j = sv - 1; j > 0; --j) loop.emplace_back(0, j);
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const auto [ai, aj] = loop[k];
    const auto [bi, bj] = loop[(k + 1) % loop.size()];
    mesh.faces.push_back({top(bi, bj), top(ai, aj), bottom(ai, aj)});
    mesh.faces.push_back({top(bi, bj), bottom(ai, aj), bottom(bi, bj)});
  }
  if (mesh.signed_volume() < 0.0)
    for (auto& f : mesh.faces) std::swap(f[1], f[2]);
  return mesh;
}

}  // namespace topomorph
