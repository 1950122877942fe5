// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: ray casts and closest points through CGAL's AABB tree.
#include "core/geometry/cgal/aabb_mesh.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using CgalTree = CGAL::AABB_tree<Traits>;

Point to_point(const Vec3& p) { return {p.x(), p.y(), p.z()}; }
Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

struct AabbMesh::Tree {
  std::vector<Triangle> triangles;   // faces with area only
  std::vector<std::uint32_t> faces;  // input face index of each triangle
  CgalTree tree;
};

AabbMesh::AabbMesh(const TriangleMesh& mesh) : tree_(std::make_unique<Tree>()) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    TOPOMORPH_CHECK(mesh.vertices[i].allFinite(), "mesh vertex " + std::to_string(i) + " is not finite");
  normals_.assign(mesh.faces.size(), Vec3::Zero());
  tree_->triangles.reserve(mesh.faces.size());
  tree_->faces.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    for (std::uint32_t v : face)
      TOPOMORPH_CHECK(v < mesh.vertices.size(), "mesh face " + std::to_string(f) + " names vertex " + std::to_string(v) + " of " +
                                                    std::to_string(mesh.vertices.size()));
    const Vec3 n = (mesh.vertices[face[1]] - mesh.vertices[face[0]]).cross(mesh.vertices[face[2]] - mesh.vertices[face[0]]);
    const Triangle t(to_point(mesh.vertices[face[0]]), to_point(mesh.vertices[face[1]]), to_point(mesh.vertices[face[2]]));
    // Faces without area (or collinear corners) cannot be hit; CGAL's predicates would see them as
    // degenerate primitives, so they stay out of the tree.
    if (!(n.norm() > 0.0) || t.is_degenerate()) continue;
    normals_[f] = n.normalized();
    tree_->triangles.push_back(t);
    tree_->faces.push_back(static_cast<std::uint32_t>(f));
  }
  TOPOMORPH_CHECK(!tree_->triangles.empty(), "mesh has no face with area");
  tree_->tree.insert(tree_->triangles.cbegin(), tree_->triangles.cend());
  // Both lazy structures are built now, so const queries never write (thread safety).
  tree_->tree.build();
  tree_->tree.accelerate_distance_queries();
}

AabbMesh::~AabbMesh() = default;
AabbMesh::AabbMesh(AabbMesh&&) noexcept = default;
AabbMesh& AabbMesh::operator=(AabbMesh&&) noexcept = default;

std::optional<AabbMesh::Hit> AabbMesh::first_hit(const Vec3& origin, const Vec3& direction) const {
  const double length = direction.norm();
  TOPOMORPH_CHECK(length > 0.0 && origin.allFinite() && direction.allFinite(), "ray with a zero or non-finite direction");
  const Vec3 unit = direction / length;
  const Kernel::Ray_3 ray(to_point(origin), Kernel::Vector_3(unit.x(), unit.y(), unit.z()));
  const auto hit = tree_->tree.first_intersection(ray);
  if (!hit) return std::nullopt;
  const Triangle& t = *hit->second;
  Vec3 at;
  if (const Point* p = boost::get<Point>(&hit->first)) {
    at = to_vec(*p);
  } else if (const Kernel::Segment_3* s = boost::get<Kernel::Segment_3>(&hit->first)) {
    const Vec3 a = to_vec(s->source()), b = to_vec(s->target());
    at = (a - origin).dot(unit) <= (b - origin).dot(unit) ? a : b;
  } else {
    return std::nullopt;
  }
  // The predicates are exact but the intersection point is constructed in floating point: a ray
  // that touches a face where it starts while running almost in its plane (leaving a mesh vertex
  // along a nearly flat cap) gets a point far down the plane. A point off its face is such a
  // case; the touch is then where the face comes closest to the origin.
  const Kernel kernel;
  const double size = std::sqrt(
      std::max({CGAL::squared_distance(t[0], t[1]), CGAL::squared_distance(t[1], t[2]), CGAL::squared_distance(t[2], t[0])}));
  if (CGAL::squared_distance(to_point(at), t) > 1e-12 * size * size)
    at = to_vec(kernel.construct_projected_point_3_object()(t, to_point(origin)));
  const auto index = static_cast<std::size_t>(hit->second - tree_->triangles.cbegin());
  return Hit{std::max(0.0, (at - origin).dot(unit)), tree_->faces[index]};
}

AabbMesh::Closest AabbMesh::closest(const Vec3& p) const {
  TOPOMORPH_CHECK(p.allFinite(), "closest-point query at a non-finite point");
  const auto [point, id] = tree_->tree.closest_point_and_primitive(to_point(p));
  const Vec3 q = to_vec(point);
  const auto index = static_cast<std::size_t>(id - tree_->triangles.cbegin());
  return Closest{q, tree_->faces[index], (q - p).squaredNorm()};
}

}  // namespace topomorph
