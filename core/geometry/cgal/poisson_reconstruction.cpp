// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: CGAL's Poisson surface reconstruction (the thesis' and the authors' choice), kept for
// comparison with mesh_implicit_surface. Compiled with CGAL_EIGEN3_ENABLED (its default solver).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Poisson_reconstruction_function.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/make_surface_mesh.h>
#include <CGAL/property_map.h>

#include <cmath>
#include <utility>

#include "core/common/errors.h"
#include "core/common/rng.h"
#include "core/geometry/cgal/surface_reconstruction.h"

namespace topomorph {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using PointNormal = std::pair<Point, Vector>;
using Poisson = CGAL::Poisson_reconstruction_function<Kernel>;
using SmTriangulation = CGAL::Surface_mesh_default_triangulation_3;
using C2t3 = CGAL::Complex_2_in_triangulation_3<SmTriangulation>;
using Surface = CGAL::Implicit_surface_3<Kernel, Poisson>;
using Mesh = CGAL::Surface_mesh<Point>;
constexpr std::uint64_t kPoissonJitterSeed = 0x9e3779b97f4a7c15ULL;
}  // namespace

TriangleMesh poisson_surface(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                             const SurfaceMeshingCriteria& criteria) {
  TOPOMORPH_CHECK(points.size() == normals.size(), "Poisson reconstruction: points and normals differ in count");
  TOPOMORPH_CHECK(points.size() >= 8, "Poisson reconstruction needs at least 8 oriented points");
  TOPOMORPH_CHECK(criteria.facet_size > 0.0 && criteria.facet_distance > 0.0 && criteria.facet_angle > 0.0 &&
                      criteria.facet_angle <= 30.0 && criteria.relative_error > 0.0,
                  "surface meshing criteria must be positive (facet angle at most 30 degrees)");
  // Samples of flat faces lie on grids: four coplanar, cocircular points give CGAL's Delaunay
  // refinement a flat cell whose exact circumcentre divides by zero (a SIGFPE inside GMP). A
  // deterministic jitter of 1e-6 of the box diagonal (far below the facet distance bound)
  // breaks those ties; the seed is fixed, so the result is the same on every run.
  const double jitter = 1e-6 * bounding_box(points).diagonal().norm();
  Rng rng(kPoissonJitterSeed);
  std::vector<PointNormal> input;
  input.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    TOPOMORPH_CHECK(points[i].allFinite() && normals[i].allFinite(), "Poisson reconstruction input is not finite");
    const Vec3 n = normals[i].normalized();
    const Vec3 p = points[i] + jitter * Vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    input.emplace_back(Point(p.x(), p.y(), p.z()), Vector(n.x(), n.y(), n.z()));
  }
  Poisson function(input.begin(), input.end(), CGAL::First_of_pair_property_map<PointNormal>(),
                   CGAL::Second_of_pair_property_map<PointNormal>());
  if (!function.compute_implicit_function()) return {};
  // As CGAL's poisson_surface_reconstruction_delaunay(): a sphere around the points, centred on a
  // point the function places inside, five radii wide; the manifold tag (CGAL's default allows a
  // boundary) so the result is closed.
  const Point inner = function.get_inner_point();
  const auto sphere = function.bounding_sphere();
  const double radius = 5.0 * std::sqrt(sphere.squared_radius());
  SmTriangulation tr;
  C2t3 c2t3(tr);
  // Bisection to a thousandth of the distance bound (CGAL's rule), relative to the sphere radius.
  const Surface surface(function, Kernel::Sphere_3(inner, radius * radius), criteria.facet_distance * 1e-3 / radius);
  const CGAL::Surface_mesh_default_criteria_3<SmTriangulation> mesh_criteria(criteria.facet_angle, criteria.facet_size,
                                                                             criteria.facet_distance);
  CGAL::make_surface_mesh(c2t3, surface, mesh_criteria, CGAL::Manifold_tag());
  if (tr.number_of_vertices() == 0) return {};
  Mesh mesh;
  CGAL::facets_in_complex_2_to_triangle_mesh(c2t3, mesh);
  TriangleMesh out;
  out.vertices.reserve(mesh.number_of_vertices());
  for (const auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (const auto f : mesh.faces()) {
    std::array<std::uint32_t, 3> face{};
    std::size_t k = 0;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      if (k < 3) face[k++] = static_cast<std::uint32_t>(v.idx());
    if (k == 3) out.faces.push_back(face);
  }
  if (out.signed_volume() < 0.0)
    for (auto& f : out.faces) std::swap(f[0], f[1]);
  return out;
}

}  // namespace topomorph
