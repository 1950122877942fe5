// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the surface pieces under reconstruct_part: the CGAL mesher over a sampled implicit
// (core/geometry/cgal/surface_reconstruction.h), the point implicit (core/blend/point_implicit.h),
// and deform_part_mesh (core/blend/reconstruct_part.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/blend/point_implicit.h"
#include "core/blend/reconstruct_part.h"
#include "core/common/errors.h"
#include "core/geometry/cgal/aabb_mesh.h"
#include "core/geometry/cgal/surface_reconstruction.h"
#include "core/synthetic/plate_mesh.h"
#include "core/synthetic/tube_mesh.h"
#include "tests/core/blend/reconstruction_fixtures.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::flat_sheet;
using testing::line_curve;

// Signed distance of a box (negative inside) sampled on a grid around it.
GridImplicit box_grid(const Box3& box, double cell) {
  GridImplicit g;
  g.cell = cell;
  g.origin = box.min() - Vec3::Constant(4 * cell);
  for (int a = 0; a < 3; ++a)
    g.dims[static_cast<std::size_t>(a)] = static_cast<std::size_t>(std::ceil((box.sizes()[a] + 8 * cell) / cell)) + 1;
  g.values.resize(g.dims[0] * g.dims[1] * g.dims[2]);
  for (std::size_t k = 0; k < g.dims[2]; ++k)
    for (std::size_t j = 0; j < g.dims[1]; ++j)
      for (std::size_t i = 0; i < g.dims[0]; ++i) {
        const Vec3 p = g.origin + cell * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
        const Vec3 d = (p - box.center()).cwiseAbs() - 0.5 * box.sizes();
        const double outside = d.cwiseMax(0.0).norm(), inside = std::min(d.maxCoeff(), 0.0);
        g.values[i + g.dims[0] * (j + g.dims[1] * k)] = static_cast<float>(outside + inside);
      }
  return g;
}

TEST(MeshImplicitSurface, BoxSlabIsClosedOrientedAndOnTheSurface) {
  const Box3 box(Vec3(0, 0, 0), Vec3(0.4, 0.5, 0.04));
  const double cell = 0.55 / 128;
  const GridImplicit g = box_grid(box, cell);
  const TriangleMesh m = mesh_implicit_surface(g, {.facet_size = 3 * cell, .facet_distance = 0.4 * cell});
  ASSERT_FALSE(m.faces.empty());
  EXPECT_EQ(testing::closed_oriented_problem(m), "");
  EXPECT_GT(m.signed_volume(), 0.0);
  EXPECT_LT(m.faces.size(), 40000u);
  EXPECT_NEAR(m.signed_volume(), 0.4 * 0.5 * 0.04, 0.1 * 0.4 * 0.5 * 0.04);
  for (const Vec3& v : m.vertices) EXPECT_LT(std::abs(g.value(v)), 0.2 * cell);
}

TEST(AabbMesh, RaysFromInsideHitTheNearestFace) {
  const AabbMesh box(testing::box_mesh(Box3(Vec3(0, 0, 0), Vec3(1, 2, 3))));
  const Vec3 c(0.5, 1.0, 1.5);
  EXPECT_NEAR(box.first_hit(c, Vec3(1, 0, 0))->distance, 0.5, 1e-12);
  EXPECT_NEAR(box.first_hit(c, Vec3(0, -2, 0))->distance, 1.0, 1e-12);  // direction need not be unit
  EXPECT_NEAR(box.first_hit(c, Vec3(0, 0, 1))->distance, 1.5, 1e-12);
  const auto hit = box.first_hit(c, Vec3(0, 0, 1));
  EXPECT_NEAR(box.face_normal(hit->face).z(), 1.0, 1e-12);
  EXPECT_FALSE(box.first_hit(Vec3(0.5, 1.0, 5.0), Vec3(0, 0, 1)).has_value());  // beyond, pointing away
  EXPECT_NEAR(box.first_hit(Vec3(0.5, 1.0, 5.0), Vec3(0, 0, -1))->distance, 2.0, 1e-12);
}

TEST(AabbMesh, RayAlongAFaceHitsAtItsEntry) {
  const AabbMesh box(testing::box_mesh(Box3(Vec3(0, 0, 0), Vec3(1, 1, 1))));
  // Starting on the top face and running along it: the face is hit where the ray is (distance 0).
  const auto on = box.first_hit(Vec3(0.5, 0.5, 1.0), Vec3(0.3, 0.7, 0.0));
  ASSERT_TRUE(on.has_value());
  EXPECT_LT(on->distance, 1e-9);
  // Starting beside the box in the plane of its top face: the entry edge.
  const auto side = box.first_hit(Vec3(-1.0, 0.5, 1.0), Vec3(1, 0, 0));
  ASSERT_TRUE(side.has_value());
  EXPECT_NEAR(side->distance, 1.0, 1e-9);
}

TEST(AabbMesh, RayLeavingAVertexAlmostInItsFacePlaneTouchesThere) {
  // A cone-like cap: a fan around a centre vertex, nearly flat; a ray leaving the centre almost
  // along the cap used to get a constructed hit point far down the cap's plane.
  TriangleMesh cap;
  cap.vertices.emplace_back(0, 0, 0.0001);
  for (int k = 0; k < 8; ++k) cap.vertices.emplace_back(0.02 * std::cos(k * 0.785398), 0.02 * std::sin(k * 0.785398), 0.0);
  for (std::uint32_t k = 0; k < 8; ++k) cap.faces.push_back({0, 1 + k, 1 + (k + 1) % 8});
  const AabbMesh tree(cap);
  for (double a = 0.0; a < 6.28; a += 0.3) {
    const auto hit = tree.first_hit(cap.vertices[0], Vec3(std::cos(a), std::sin(a), 0.003));
    if (hit) {
      EXPECT_LT(hit->distance, 0.03) << a;
    }
  }
}

TEST(AabbMesh, ClosestPointIsOnTheSurface) {
  const AabbMesh box(testing::box_mesh(Box3(Vec3(0, 0, 0), Vec3(1, 1, 1))));
  const auto c = box.closest(Vec3(0.5, 0.5, 1.3));
  EXPECT_NEAR(c.squared_distance, 0.09, 1e-12);
  EXPECT_NEAR(c.point.z(), 1.0, 1e-12);
  EXPECT_THROW(AabbMesh(TriangleMesh{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, {{0, 1, 2}}}), InvalidInput);
}

// Oriented area samples of a mesh (points and their faces' outward normals).
void oriented_samples(const TriangleMesh& mesh, std::size_t count, std::vector<Vec3>& points, std::vector<Vec3>& normals) {
  const AabbMesh tree(mesh);
  const std::vector<Vec3> all = sample_surface(mesh, count);
  for (std::size_t i = mesh.vertices.size(); i < all.size(); ++i) {
    points.push_back(all[i]);
    normals.push_back(tree.face_normal(tree.closest(all[i]).face));
  }
}

TEST(PointImplicit, PlateSamplesMeshToAClosedSlabNearThePlate) {
  const TriangleMesh plate = testing::box_mesh(Box3(Vec3(0, 0, 0), Vec3(0.4, 0.5, 0.04)));
  std::vector<Vec3> points, normals;
  oriented_samples(plate, 24000, points, normals);
  const double cell = 1.1 * 0.5 / 128;
  const GridImplicit g = point_implicit(points, normals, {.cell = cell, .width = cell});
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (g.value(points[i] + 1.5 * cell * normals[i]) < 0.0 || g.value(points[i] - 1.5 * cell * normals[i]) > 0.0) ++wrong;
  EXPECT_LT(wrong, points.size() / 100);
  const TriangleMesh m = mesh_implicit_surface(g, {.facet_size = 3 * cell, .facet_distance = 0.4 * cell});
  EXPECT_EQ(testing::closed_oriented_problem(m), "");
  EXPECT_LT(m.faces.size(), 40000u);
  EXPECT_LT(testing::mean_surface_distance(m, plate), 0.01 * testing::diagonal(plate));
}

// The InvalidInput message of `f`, or "" when it does not throw one.
template <typename F>
std::string invalid_input_message(F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

double max_vertex_gap(const TriangleMesh& a, const TriangleMesh& b) {
  double gap = 0.0;
  for (std::size_t i = 0; i < a.vertices.size(); ++i) gap = std::max(gap, (a.vertices[i] - b.vertices[i]).norm());
  return gap;
}

TEST(DeformPartMesh, SameSkeletonReturnsTheMesh) {
  const BSplineCurve curve = line_curve({0, 0, 0}, {0.1, 0.3, 0.6}, 7);
  BSplineCurve bent = curve;
  bent.controls()[3] += Vec3(0.05, -0.04, 0.0);
  const TriangleMesh tube = tube_mesh(bent, {.radius = 0.03});
  const TriangleMesh t2 = deform_part_mesh(tube, bent, bent, "leg");
  EXPECT_EQ(t2.faces, tube.faces);
  EXPECT_LT(max_vertex_gap(t2, tube), 1e-9);
  const BSplineSheet sheet = flat_sheet({0, 0, 0.4}, {0.5, 0, 0}, {0, 0.4, 0.1}, 4);
  const TriangleMesh plate = plate_mesh(sheet, {.thickness = 0.03});
  const TriangleMesh p2 = deform_part_mesh(plate, sheet, sheet, "seat");
  EXPECT_EQ(p2.faces, plate.faces);
  EXPECT_LT(max_vertex_gap(p2, plate), 1e-9);
}

TEST(DeformPartMesh, FollowsAMovedAndStretchedSkeleton) {
  const BSplineCurve curve = line_curve({0, 0, 0}, {0, 0, 0.5}, 5);
  const TriangleMesh tube = tube_mesh(curve, {.radius = 0.02});
  // Translated: every vertex moves by the translation.
  BSplineCurve moved = curve;
  moved.transform(Affine3(Eigen::Translation3d(0.2, -0.1, 0.3)));
  const TriangleMesh m = deform_part_mesh(tube, curve, moved, "leg");
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    EXPECT_LT((m.vertices[i] - tube.vertices[i] - Vec3(0.2, -0.1, 0.3)).norm(), 1e-9);
  // Twice as long along a new direction: the radius stays, the length doubles.
  const BSplineCurve longer = line_curve({0, 0, 0}, {1.0, 0, 0}, 5);
  const TriangleMesh l = deform_part_mesh(tube, curve, longer, "leg");
  const Box3 b = l.bounding_box();
  EXPECT_NEAR(b.sizes().x(), 1.0, 0.03);
  EXPECT_NEAR(b.sizes().y(), 0.04, 0.004);
  EXPECT_NEAR(b.sizes().z(), 0.04, 0.004);
  EXPECT_GT(l.signed_volume(), 0.0);
}

TEST(DeformPartMesh, SheetOntoACollapsedSheetFollowsItsCurve) {
  // A sheet fitted onto a curve by GeoTopo: all its rows alike. The mesh follows the curve.
  const BSplineSheet panel = flat_sheet({0, 0, 0.5}, {0.4, 0, 0}, {0, 0, 0.3}, 4);
  const TriangleMesh mesh = plate_mesh(panel, {.thickness = 0.02});
  BSplineSheet bar = panel;
  for (std::size_t i = 0; i < bar.count_u(); ++i)
    for (std::size_t j = 0; j < bar.count_v(); ++j)
      bar.controls()[i * bar.count_v() + j] = Vec3(0.1 + 0.5 * static_cast<double>(j) / 3.0, 0.2, 0.9);
  const TriangleMesh m = deform_part_mesh(mesh, panel, bar, "back");
  const Box3 b = m.bounding_box();
  EXPECT_NEAR(b.center().z(), 0.9, 0.03);
  EXPECT_NEAR(b.center().y(), 0.2, 0.03);
  EXPECT_NEAR(b.sizes().x(), 0.5, 0.05);
  for (const Vec3& v : m.vertices) ASSERT_TRUE(v.allFinite());
}

TEST(DeformPartMesh, BadInputNamesThePart) {
  const BSplineCurve curve = line_curve({0, 0, 0}, {0, 0, 0.5}, 5);
  const TriangleMesh tube = tube_mesh(curve, {.radius = 0.02});
  BSplineCurve nan = curve;
  nan.controls()[1].z() = std::numeric_limits<double>::quiet_NaN();
  const auto names = [](const std::string& message, const std::string& what) {
    return message.find("'leg'") != std::string::npos && message.find(what) != std::string::npos;
  };
  EXPECT_TRUE(names(invalid_input_message([&] { (void)deform_part_mesh(tube, curve, nan, "leg"); }), "not finite"));
  EXPECT_TRUE(names(invalid_input_message([&] {
                      (void)deform_part_mesh(tube, curve, line_curve({0, 0, 0}, {1, 0, 0}, 6), "leg");
                    }),
                    "controls"));
  EXPECT_TRUE(names(invalid_input_message([&] {
                      (void)deform_part_mesh(tube, curve, flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 4), "leg");
                    }),
                    "sheet"));
  EXPECT_TRUE(names(invalid_input_message([&] { (void)deform_part_mesh(TriangleMesh{}, curve, curve, "leg"); }), "empty"));
  TriangleMesh broken = tube;
  broken.faces[2][1] = static_cast<std::uint32_t>(tube.vertices.size() + 4);
  EXPECT_TRUE(names(invalid_input_message([&] { (void)deform_part_mesh(broken, curve, curve, "leg"); }), "face 2"));
}

}  // namespace
}  // namespace topomorph
