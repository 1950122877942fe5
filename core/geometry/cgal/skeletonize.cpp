// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: mean-curvature-flow skeletons through CGAL.
// The skeletonization's solver is Eigen's; CGAL only offers it with this switch on.
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED
#endif
#include "core/geometry/cgal/skeletonize.h"

#include <CGAL/Mean_curvature_flow_skeletonization.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<Mesh>;
using Skeleton = Skeletonization::Skeleton;
}  // namespace

CurveSkeleton skeletonize(const TriangleMesh& input, const SkeletonizeOptions& options) {
  TOPOMORPH_CHECK(input.faces.size() >= 4,
                  "skeletonize: a closed mesh needs at least 4 faces, this one has " + std::to_string(input.faces.size()));
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vertex;
  vertex.reserve(input.vertices.size());
  for (const Vec3& p : input.vertices) {
    TOPOMORPH_CHECK(p.allFinite(), "skeletonize: a vertex is not finite");
    vertex.push_back(mesh.add_vertex(Point(p.x(), p.y(), p.z())));
  }
  for (std::size_t f = 0; f < input.faces.size(); ++f) {
    const auto& face = input.faces[f];
    for (std::uint32_t i : face)
      TOPOMORPH_CHECK(i < vertex.size(), "skeletonize: face " + std::to_string(f) + " indexes a missing vertex");
    // Surface_mesh refuses faces that would make an edge non-manifold or flip orientation.
    if (mesh.add_face(vertex[face[0]], vertex[face[1]], vertex[face[2]]) == Mesh::null_face())
      throw InvalidInput("skeletonize: face " + std::to_string(f) + " makes the mesh non-manifold or inconsistently oriented");
  }
  if (!CGAL::is_closed(mesh)) throw InvalidInput("skeletonize: the mesh has borders (it is not closed)");
  for (Mesh::Vertex_index v : mesh.vertices())
    if (mesh.is_isolated(v))
      throw InvalidInput("skeletonize: vertex " + std::to_string(static_cast<std::size_t>(v)) + " is in no face");

  const auto box = input.bounding_box();
  const double diagonal = (box.max() - box.min()).norm();
  Skeleton skeleton;
  try {
    Skeletonization mcs(mesh);
    mcs.set_quality_speed_tradeoff(options.quality_speed_tradeoff);
    mcs.set_is_medially_centered(options.medially_centered);
    mcs.set_medially_centered_speed_tradeoff(options.medial_speed_tradeoff);
    mcs.set_max_iterations(static_cast<int>(options.max_iterations));
    mcs.set_area_variation_factor(options.area_variation_factor);
    mcs.set_min_edge_length(options.min_edge_length_ratio * diagonal);
    mcs(skeleton);
  } catch (const std::exception& e) {
    throw InvalidInput(std::string("skeletonize: CGAL failed: ") + e.what());
  }

  CurveSkeleton out;
  const std::size_t n = boost::num_vertices(skeleton);
  out.points.reserve(n);
  out.mesh_vertices.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const Point& p = skeleton[v].point;
    out.points.emplace_back(p.x(), p.y(), p.z());
    for (const auto mv : skeleton[v].vertices)
      out.mesh_vertices[v].push_back(static_cast<std::uint32_t>(static_cast<std::size_t>(mv)));
  }
  for (auto [e, end] = boost::edges(skeleton); e != end; ++e)
    out.edges.push_back(
        {static_cast<std::uint32_t>(boost::source(*e, skeleton)), static_cast<std::uint32_t>(boost::target(*e, skeleton))});
  return out;
}

}  // namespace topomorph
