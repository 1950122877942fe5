// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the zero set of a sampled implicit function meshed by CGAL Mesh_3 (surface only).
#include "core/geometry/cgal/surface_reconstruction.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "core/common/errors.h"

namespace topomorph {

double GridImplicit::value(const Vec3& p) const {
  // Coordinates in node units, clamped into the grid: beyond it the outer layer's (positive)
  // values continue, so the zero set never leaves the grid.
  double c[3];
  std::size_t i0[3];
  double f[3];
  const Vec3 local = axes.transpose() * (p - origin);
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(local[a] / cell, 0.0, static_cast<double>(dims[a] - 1));
    i0[a] = std::min(static_cast<std::size_t>(c[a]), dims[a] - 2);
    f[a] = c[a] - static_cast<double>(i0[a]);
  }
  const std::size_t sx = 1, sy = dims[0], sz = dims[0] * dims[1];
  const std::size_t base = i0[0] + dims[0] * (i0[1] + dims[1] * i0[2]);
  auto at = [&](std::size_t dx, std::size_t dy, std::size_t dz) {
    return static_cast<double>(values[base + dx * sx + dy * sy + dz * sz]);
  };
  const double x00 = at(0, 0, 0) + f[0] * (at(1, 0, 0) - at(0, 0, 0));
  const double x10 = at(0, 1, 0) + f[0] * (at(1, 1, 0) - at(0, 1, 0));
  const double x01 = at(0, 0, 1) + f[0] * (at(1, 0, 1) - at(0, 0, 1));
  const double x11 = at(0, 1, 1) + f[0] * (at(1, 1, 1) - at(0, 1, 1));
  const double y0 = x00 + f[1] * (x10 - x00);
  const double y1 = x01 + f[1] * (x11 - x01);
  return y0 + f[2] * (y1 - y0);
}

Box3 GridImplicit::box() const {
  Box3 b;
  for (int corner = 0; corner < 8; ++corner)
    b.extend(node((corner & 1) ? dims[0] - 1 : 0, (corner & 2) ? dims[1] - 1 : 0, (corner & 4) ? dims[2] - 1 : 0));
  return b;
}

namespace detail_mesh3 {
using Domain = CGAL::Labeled_mesh_domain_3<CGAL::Exact_predicates_inexact_constructions_kernel>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
}  // namespace detail_mesh3
using C3t3Type = CGAL::Mesh_complex_3_in_triangulation_3<detail_mesh3::Tr>;

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Domain = CGAL::Labeled_mesh_domain_3<Kernel>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = C3t3Type;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

}  // namespace
}  // namespace topomorph

// When Mesh_3 meets one of its internal failures ("... is already inserted on surface", a
// refinement point coinciding with a vertex) it first dumps the complex into files in the working
// directory. core writes no files: for this complex type the dump is a no-op, and the failure
// (thrown as CGAL::Failure_exception) is handled below.
template <>
struct CGAL::Dump_c3t3<topomorph::C3t3Type, true> {
  void dump_c3t3(const topomorph::C3t3Type&, const std::string&) const {}
};

namespace topomorph {
namespace {

// The implicit as CGAL reads it (copied into the domain's function wrapper: a pointer only).
struct GridFunction {
  const GridImplicit* grid;
  Kernel::FT operator()(const Point& p) const { return grid->value(Vec3(p.x(), p.y(), p.z())); }
};

void check_grid(const GridImplicit& g) {
  TOPOMORPH_CHECK(g.cell > 0.0 && std::isfinite(g.cell), "implicit grid cell must be positive and finite");
  TOPOMORPH_CHECK(g.origin.allFinite(), "implicit grid origin is not finite");
  TOPOMORPH_CHECK((g.axes.transpose() * g.axes - Mat3::Identity()).norm() < 1e-9 && g.axes.determinant() > 0.0,
                  "implicit grid axes must be orthonormal and right-handed");
  for (std::size_t d : g.dims) TOPOMORPH_CHECK(d >= 2, "implicit grid needs at least 2 nodes per axis");
  TOPOMORPH_CHECK(g.values.size() == g.dims[0] * g.dims[1] * g.dims[2], "implicit grid value count does not match its dims");
  const auto [nx, ny, nz] = g.dims;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const float v = g.values[i + nx * (j + ny * k)];
        TOPOMORPH_CHECK(std::isfinite(v), "implicit grid value is not finite");
        const bool outer = i == 0 || j == 0 || k == 0 || i + 1 == nx || j + 1 == ny || k + 1 == nz;
        if (outer) TOPOMORPH_CHECK(v > 0.0f, "implicit grid's outer node layer must be outside (positive)");
      }
}

// Surface facets of the complex, oriented outward of subdomain 1 (the inside); vertex numbers in
// the order the facet iteration (deterministic: the triangulation's storage order) reaches them.
TriangleMesh extract_surface(const C3t3& c3t3) {
  TriangleMesh out;
  std::unordered_map<Tr::Vertex_handle, std::uint32_t> index;
  const Tr& tr = c3t3.triangulation();
  for (auto it = c3t3.facets_in_complex_begin(); it != c3t3.facets_in_complex_end(); ++it) {
    const Tr::Cell_handle c = it->first;
    const int s = it->second;
    std::array<std::uint32_t, 3> face{};
    for (int i = 1; i < 4; ++i) {
      const Tr::Vertex_handle v = c->vertex((s + i) & 3);
      auto [pos, inserted] = index.try_emplace(v, static_cast<std::uint32_t>(out.vertices.size()));
      if (inserted) {
        const Point p = tr.geom_traits().construct_point_3_object()(tr.point(c, (s + i) & 3));
        out.vertices.emplace_back(p.x(), p.y(), p.z());
      }
      face[static_cast<std::size_t>(i - 1)] = pos->second;
    }
    // Facet s of a positively oriented cell lists (s+1, s+2, s+3) with its normal into the cell for
    // even s; orient every facet away from the inside subdomain.
    const bool cell_inside = c3t3.subdomain_index(c) != 0;
    if (cell_inside == (s % 2 == 1)) std::swap(face[0], face[1]);
    out.faces.push_back(face);
  }
  // The rule above fixes one orientation for all facets; the enclosed volume decides its sign.
  if (out.signed_volume() < 0.0)
    for (auto& f : out.faces) std::swap(f[0], f[1]);
  return out;
}

using Edge = std::pair<std::size_t, std::size_t>;

// Grid edges (pairs of node indices) whose ends differ in sign, in node order.
std::vector<Edge> crossing_edges(const GridImplicit& g) {
  const auto [nx, ny, nz] = g.dims;
  const std::size_t count = nx * ny * nz;
  const std::size_t stride[3] = {1, nx, nx * ny};
  std::vector<Edge> all;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t c[3] = {i % nx, (i / nx) % ny, i / (nx * ny)};
    for (int a = 0; a < 3; ++a) {
      const std::size_t j = i + stride[a];
      if (c[a] + 1 < g.dims[static_cast<std::size_t>(a)] && (g.values[i] < 0.0f) != (g.values[j] < 0.0f)) all.emplace_back(i, j);
    }
  }
  return all;
}

// Start edges. The mesher only sees the surface where a Voronoi edge of its points has one end
// inside and one outside, so sparse start points on a plate thinner than their spacing see
// nothing at all. Start points therefore come in clusters: the crossing edges leaving every other
// node within two nodes of a cluster centre (a patch a few cells wide, both sides of a thin plate
// included). The centres are the first crossing of every connected inside region (6-connected
// nodes < 0: no piece is missed) and `spread` more evenly strided over all crossings; refinement
// grows the surface out from the clusters.
std::vector<Edge> start_edges(const GridImplicit& g, const std::vector<Edge>& all, std::size_t spread) {
  const auto [nx, ny, nz] = g.dims;
  const std::size_t count = nx * ny * nz;
  const std::size_t stride[3] = {1, nx, nx * ny};
  auto inside = [&](std::size_t i) { return g.values[i] < 0.0f; };
  std::vector<std::uint32_t> region(count, 0);
  std::vector<std::size_t> stack;
  std::uint32_t regions = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (!inside(i) || region[i] != 0) continue;
    region[i] = ++regions;
    stack.assign(1, i);
    while (!stack.empty()) {
      const std::size_t j = stack.back();
      stack.pop_back();
      const std::size_t c[3] = {j % nx, (j / nx) % ny, j / (nx * ny)};
      for (int a = 0; a < 3; ++a) {
        const std::size_t st = stride[a];
        const bool has_lo = c[a] > 0, has_hi = c[a] + 1 < g.dims[static_cast<std::size_t>(a)];
        for (const std::size_t k : {has_lo ? j - st : j, has_hi ? j + st : j}) {
          if (k == j || !inside(k) || region[k] != 0) continue;
          region[k] = regions;
          stack.push_back(k);
        }
      }
    }
  }
  std::vector<std::size_t> centres;
  std::vector<std::uint8_t> seeded(regions + 1, 0);
  for (const Edge& e : all) {
    const std::uint32_t r = region[inside(e.first) ? e.first : e.second];
    if (seeded[r] == 0) {
      seeded[r] = 1;
      centres.push_back(e.first);
    }
  }
  const std::size_t step = std::max<std::size_t>(1, all.size() / std::max<std::size_t>(1, spread));
  for (std::size_t k = step / 2; k < all.size() && centres.size() < regions + spread; k += step) centres.push_back(all[k].first);
  std::vector<Edge> out;
  constexpr std::ptrdiff_t kReach = 2;
  for (const std::size_t c : centres) {
    const auto cx = static_cast<std::ptrdiff_t>(c % nx), cy = static_cast<std::ptrdiff_t>((c / nx) % ny),
               cz = static_cast<std::ptrdiff_t>(c / (nx * ny));
    for (std::ptrdiff_t z = std::max<std::ptrdiff_t>(0, cz - kReach); z <= std::min<std::ptrdiff_t>(cz + kReach, nz - 1); ++z)
      for (std::ptrdiff_t y = std::max<std::ptrdiff_t>(0, cy - kReach); y <= std::min<std::ptrdiff_t>(cy + kReach, ny - 1); ++y)
        for (std::ptrdiff_t x = std::max<std::ptrdiff_t>(0, cx - kReach); x <= std::min<std::ptrdiff_t>(cx + kReach, nx - 1);
             ++x) {
          // Every other node in each direction: start points about two cells apart, close enough to
          // see both sides of a plate three cells thin, sparse enough not to force tiny facets.
          if (((x - cx) | (y - cy) | (z - cz)) & 1) continue;
          const std::size_t i =
              static_cast<std::size_t>(x) + nx * (static_cast<std::size_t>(y) + ny * static_cast<std::size_t>(z));
          const std::size_t pos[3] = {static_cast<std::size_t>(x), static_cast<std::size_t>(y), static_cast<std::size_t>(z)};
          for (int a = 0; a < 3; ++a)
            if (pos[a] + 1 < g.dims[static_cast<std::size_t>(a)] && inside(i) != inside(i + stride[a]))
              out.emplace_back(i, i + stride[a]);
        }
  }
  // Overlapping clusters name some edges twice; inserting a point twice is harmless but wasted.
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}
}  // namespace

namespace {

// True when every directed edge appears once and its reverse too: closed, consistently oriented.
bool closed_and_oriented(const TriangleMesh& m) {
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * m.faces.size());
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = f[static_cast<std::size_t>(k)], b = f[static_cast<std::size_t>((k + 1) % 3)];
      if (a == b) return false;
      edges.push_back(a << 32 | b);
    }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
  for (const std::uint64_t e : edges)
    if (!std::binary_search(edges.begin(), edges.end(), (e << 32) | (e >> 32))) return false;
  return true;
}

// One meshing run. Throws CGAL::Failure_exception when Mesh_3 fails internally.
TriangleMesh mesh_once(const GridImplicit& implicit, const SurfaceMeshingCriteria& criteria, bool manifold) {
  const std::vector<Edge> all = crossing_edges(implicit);
  // Fewer than four crossings: nothing bigger than a cell is inside.
  if (all.size() < 4) return {};
  namespace params = CGAL::parameters;
  const Box3 box = implicit.box();
  CGAL::Random rng(0);
  const Domain domain = Domain::create_implicit_mesh_domain(
      GridFunction{&implicit},
      Kernel::Iso_cuboid_3(box.min().x(), box.min().y(), box.min().z(), box.max().x(), box.max().y(), box.max().z()),
      params::relative_error_bound = criteria.relative_error, params::p_rng = &rng);
  C3t3 c3t3;
  const auto intersect = domain.construct_intersection_object();
  const auto weighted = c3t3.triangulation().geom_traits().construct_weighted_point_3_object();
  const auto [nx, ny, nz] = implicit.dims;
  auto node = [&](std::size_t i) {
    const Vec3 p = implicit.node(i % nx, (i / nx) % ny, i / (nx * ny));
    return Point(p.x(), p.y(), p.z());
  };
  auto insert = [&](const Edge& e) {
    // Bisect from the inside end, so the crossing found is the one on this edge.
    const bool first_inside = implicit.values[e.first] < 0.0f;
    const auto x = intersect(Kernel::Segment_3(node(first_inside ? e.first : e.second), node(first_inside ? e.second : e.first)));
    if (std::get<2>(x) != 2) return;
    const Tr::Vertex_handle v = c3t3.triangulation().insert(weighted(std::get<0>(x)));
    if (v == Tr::Vertex_handle()) return;
    c3t3.set_dimension(v, 2);
    c3t3.set_index(v, std::get<1>(x));
  };
  for (const Edge& e : start_edges(implicit, all, 8)) insert(e);
  // Refinement needs a full-dimensional triangulation; a closed surface's crossings are not all
  // coplanar, so more of them settle it.
  for (std::size_t k = 0; k < all.size() && c3t3.triangulation().dimension() < 3; ++k) insert(all[k]);
  if (c3t3.triangulation().dimension() < 3) return {};
  const Criteria mesh_criteria(params::facet_angle = criteria.facet_angle, params::facet_size = criteria.facet_size,
                               params::facet_distance = criteria.facet_distance);
  const auto options = params::mesh_3_options(params::maximal_number_of_vertices = criteria.max_vertices);
  if (manifold)
    CGAL::refine_mesh_3(c3t3, domain, mesh_criteria, params::no_perturb(), params::no_exude(), params::manifold(), options,
                        params::no_reset_c3t3());
  else
    CGAL::refine_mesh_3(c3t3, domain, mesh_criteria, params::no_perturb(), params::no_exude(), options, params::no_reset_c3t3());
  return extract_surface(c3t3);
}

}  // namespace

TriangleMesh mesh_implicit_surface(const GridImplicit& implicit, const SurfaceMeshingCriteria& criteria) {
  check_grid(implicit);
  TOPOMORPH_CHECK(criteria.facet_size > 0.0 && criteria.facet_distance > 0.0 && criteria.facet_angle > 0.0 &&
                      criteria.facet_angle <= 30.0 && criteria.relative_error > 0.0,
                  "surface meshing criteria must be positive (facet angle at most 30 degrees)");
  // Without the manifold option Mesh_3 is ~2-3 × faster and, on a surface smooth at the facet
  // scale, almost always closed anyway; the rare result that is not is meshed again with it.
  try {
    TriangleMesh m = mesh_once(implicit, criteria, false);
    if (closed_and_oriented(m)) return m;
    return mesh_once(implicit, criteria, true);
  } catch (const CGAL::Failure_exception&) {
  }
  // Mesh_3 occasionally fails on one configuration of points (a refinement point landing on a
  // vertex). The same surface moved by a thousandth of a cell (well below the facet distance
  // bound) gives other points; a fixed sequence of such moves keeps the result deterministic.
  GridImplicit moved = implicit;
  for (const double shift : {1e-3, -1e-3, 2e-3, -2e-3}) {
    for (std::size_t i = 0; i < moved.values.size(); ++i)
      moved.values[i] = implicit.values[i] + static_cast<float>(shift * implicit.cell);
    try {
      return mesh_once(moved, criteria, true);
    } catch (const CGAL::Failure_exception&) {
    }
  }
  throw Error("surface meshing failed: CGAL Mesh_3 failed on the surface and on four slightly moved copies of it");
}

}  // namespace topomorph
