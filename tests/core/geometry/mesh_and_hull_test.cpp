// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/geometry/cgal/convex_hull.h"
#include "core/geometry/triangle_mesh.h"

namespace topomorph {
namespace {

TriangleMesh unit_cube() {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  // Outward-facing triangles of the six faces.
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TEST(TriangleMesh, CubeAreaAndVolume) {
  const TriangleMesh cube = unit_cube();
  EXPECT_NEAR(cube.area(), 6.0, 1e-12);
  EXPECT_NEAR(cube.signed_volume(), 1.0, 1e-12);
}

TEST(TriangleMesh, SurfaceSamplesLieOnTheSurfaceAndAreDeterministic) {
  const TriangleMesh cube = unit_cube();
  const auto a = sample_surface(cube, 500);
  const auto b = sample_surface(cube, 500);
  ASSERT_EQ(a.size(), 508u);
  EXPECT_EQ(a, b);
  for (const Vec3& p : a) {
    const double dist = std::min({p.x(), 1 - p.x(), p.y(), 1 - p.y(), p.z(), 1 - p.z()});
    EXPECT_NEAR(dist, 0.0, 1e-12);
  }
}

TEST(ConvexHull, VolumeOfCubeAndDegenerateSets) {
  auto cube = unit_cube().vertices;
  cube.emplace_back(0.5, 0.5, 0.5);  // interior points do not change the hull
  EXPECT_NEAR(convex_hull_volume(cube), 1.0, 1e-12);
  EXPECT_EQ(convex_hull_volume({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)}), 0.0);  // coplanar
  EXPECT_EQ(convex_hull_volume({Vec3(0, 0, 0), Vec3(1, 1, 1)}), 0.0);
  EXPECT_EQ(convex_hull_volume({}), 0.0);
  EXPECT_THROW((void)convex_hull_volume({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, NAN)}), InvalidInput);
}

}  // namespace
}  // namespace topomorph
