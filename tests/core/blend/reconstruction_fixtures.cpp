// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: helpers of the reconstruction tests and benchmark.
#include "tests/core/blend/reconstruction_fixtures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <tuple>

#include "core/blend/reconstruct_part.h"
#include "core/geometry/cgal/aabb_mesh.h"
#include "core/geotopo/correspond.h"

namespace topomorph::testing {
namespace {

std::vector<Vec3> samples_of(const PartGeometry& g) {
  if (const auto* c = std::get_if<BSplineCurve>(&g)) return c->sample(9);
  return std::get<BSplineSheet>(g).sample(9);
}

double skeleton_distance(const PartGeometry& a, const PartGeometry& b) {
  const auto pa = samples_of(a), pb = samples_of(b);
  double sum = 0.0;
  for (const Vec3& p : pa) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& q : pb) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(pa.size());
}

PartId origin(const StructureGraph& g, const std::string& name) {
  if (auto p = g.find_part(name)) return *p;
  return g.part_id(name.substr(0, name.rfind('[')));
}

PartId closest(const StructureGraph& g, const std::vector<PartId>& candidates, const PartGeometry& geometry) {
  PartId best = candidates.front();
  double best_d = std::numeric_limits<double>::infinity();
  for (PartId p : candidates) {
    const double d = skeleton_distance(g.parts[p].geometry, geometry);
    if (d < best_d) best_d = d, best = p;
  }
  return best;
}

}  // namespace

std::string closed_oriented_problem(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = face[static_cast<std::size_t>(k)], b = face[static_cast<std::size_t>((k + 1) % 3)];
      if (a >= mesh.vertices.size() || b >= mesh.vertices.size()) return "face " + std::to_string(f) + " index out of range";
      if (a == b) return "face " + std::to_string(f) + " repeats a vertex";
      if (++directed[{a, b}] > 1) return "directed edge " + std::to_string(a) + "->" + std::to_string(b) + " used twice";
    }
  }
  for (const auto& [edge, count] : directed)
    if (directed.find({edge.second, edge.first}) == directed.end())
      return "edge " + std::to_string(edge.first) + "-" + std::to_string(edge.second) + " has one face";
  return "";
}

double mean_surface_distance(const TriangleMesh& a, const TriangleMesh& b, std::size_t samples) {
  const AabbMesh ta(a), tb(b);
  auto one_way = [samples](const TriangleMesh& from, const AabbMesh& to) {
    const std::vector<Vec3> pts = sample_surface(from, samples);
    double sum = 0.0;
    const std::size_t first = from.vertices.size();  // area samples only
    for (std::size_t i = first; i < pts.size(); ++i) sum += std::sqrt(to.closest(pts[i]).squared_distance);
    return pts.size() > first ? sum / static_cast<double>(pts.size() - first) : 0.0;
  };
  return 0.5 * (one_way(a, tb) + one_way(b, ta));
}

double diagonal(const TriangleMesh& mesh) { return mesh.bounding_box().diagonal().norm(); }

std::vector<PartPairCase> matched_part_pairs(const StructureGraph& source, const StructureGraph& target) {
  const GeoTopoResult r = correspond(source, target);
  const auto pairs = r.correspondence.pairs();
  // Target frame → source frame: GeoTopo fitted both at unit height, the searched target placed by
  // the winning run's turn about +z.
  const SearchRun& win = r.trace.runs[r.trace.winner];
  const double angle = (win.quarter_turn ? 0.5 * std::numbers::pi : 0.0) + (win.turned ? std::numbers::pi : 0.0);
  Affine3 turn = Affine3::Identity();
  turn.rotate(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
  const Affine3 ns = normalization_transform(source), nt = normalization_transform(target);
  const Affine3 to_source = r.reversed ? Affine3(ns.inverse() * turn.inverse() * nt) : Affine3(ns.inverse() * turn * nt);
  std::vector<PartPairCase> out;
  for (PartId q : r.deformed.parts.ids()) {
    const Part& d = r.deformed.parts[q];
    PartPairCase c;
    PartId s, t;
    if (!r.reversed) {
      s = origin(source, d.name);
      std::vector<PartId> partners;
      for (const auto& [a, b] : pairs)
        if (a == s) partners.push_back(b);
      if (partners.empty()) continue;
      t = closest(target, partners, d.geometry);
      c.source = source.parts[s].geometry;
      c.target = d.geometry;  // in the target's frame
    } else {
      t = origin(target, d.name);
      std::vector<PartId> partners;
      for (const auto& [a, b] : pairs)
        if (b == t) partners.push_back(a);
      if (partners.empty()) continue;
      s = closest(source, partners, d.geometry);
      c.source = d.geometry;  // in the source's frame
      c.target = target.parts[t].geometry;
    }
    c.name = source.parts[s].name + "->" + target.parts[t].name;
    c.source_mesh = *source.parts[s].mesh;
    c.target_mesh = *target.parts[t].mesh;
    c.target_mesh.transform(to_source);
    std::visit([&](auto& g) { g.transform(to_source); }, c.target);
    c.converted = source.parts[s].is_curve() != target.parts[t].is_curve();
    // A sheet against a collapsed sheet (fitted to a curve): both become curves.
    std::tie(c.source, c.target) = deformation_skeletons(c.source, c.target);
    out.push_back(std::move(c));
  }
  return out;
}

TriangleMesh box_mesh(const Box3& box) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back((k & 1) ? box.max().x() : box.min().x(), (k & 2) ? box.max().y() : box.min().y(),
                            (k & 4) ? box.max().z() : box.min().z());
  // Outward faces: -x, +x, -y, +y, -z, +z.
  const std::uint32_t q[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : q) {
    m.faces.push_back({f[0], f[1], f[2]});
    m.faces.push_back({f[0], f[2], f[3]});
  }
  return m;
}

}  // namespace topomorph::testing
