// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: mesh proximity queries through CGAL's AABB tree.
#include "core/geometry/cgal/mesh_proximity.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/common/errors.h"

namespace topomorph {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
}  // namespace

struct MeshProximity::Impl {
  std::vector<Triangle> triangles;
  Tree tree;
};

MeshProximity::MeshProximity(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  TOPOMORPH_CHECK(!mesh.faces.empty(), "mesh proximity: the mesh has no faces");
  for (const Vec3& p : mesh.vertices) TOPOMORPH_CHECK(p.allFinite(), "mesh proximity: a vertex is not finite");
  impl_->triangles.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    for (std::uint32_t i : face)
      TOPOMORPH_CHECK(i < mesh.vertices.size(), "mesh proximity: face " + std::to_string(f) + " indexes a missing vertex");
    const Vec3 &a = mesh.vertices[face[0]], &b = mesh.vertices[face[1]], &c = mesh.vertices[face[2]];
    const Triangle t(Point(a.x(), a.y(), a.z()), Point(b.x(), b.y(), b.z()), Point(c.x(), c.y(), c.z()));
    if (!t.is_degenerate()) impl_->triangles.push_back(t);  // CGAL's distance code needs proper triangles
  }
  TOPOMORPH_CHECK(!impl_->triangles.empty(), "mesh proximity: every face is degenerate (zero area)");
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

MeshProximity::~MeshProximity() = default;
MeshProximity::MeshProximity(MeshProximity&&) noexcept = default;
MeshProximity& MeshProximity::operator=(MeshProximity&&) noexcept = default;

ClosestPoint MeshProximity::closest(const Vec3& p) const {
  const Point q(p.x(), p.y(), p.z());
  const Point c = impl_->tree.closest_point(q);
  const Vec3 point(c.x(), c.y(), c.z());
  return {point, (point - p).norm()};
}

bool MeshProximity::contains(const Vec3& p) const {
  // Three fixed directions that no axis-aligned or 45° mesh feature lines up with.
  static const Kernel::Vector_3 directions[3] = {{0.5377, 0.3175, 0.7811}, {-0.6791, 0.6952, 0.2355}, {0.1938, -0.8712, 0.4510}};
  const Point q(p.x(), p.y(), p.z());
  int odd = 0;
  for (const auto& d : directions) odd += static_cast<int>(impl_->tree.number_of_intersected_primitives(Kernel::Ray_3(q, d)) % 2);
  return odd >= 2;
}

}  // namespace topomorph
