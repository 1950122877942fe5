// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: convex hull measures through CGAL.
#include "core/geometry/cgal/convex_hull.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/convex_hull_3.h>

#include "core/common/errors.h"

namespace topomorph {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Polyhedron = CGAL::Polyhedron_3<Kernel>;
}  // namespace

double convex_hull_volume(const std::vector<Vec3>& points) {
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const auto& p : points) {
    TOPOMORPH_CHECK(p.allFinite(), "convex hull input has a non-finite point");
    pts.emplace_back(p.x(), p.y(), p.z());
  }
  if (pts.size() < 4) return 0.0;
  // CGAL reports the dimension through the object it builds; only a full 3-D hull has volume.
  CGAL::Object hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  const Polyhedron* poly = CGAL::object_cast<Polyhedron>(&hull);
  if (poly == nullptr) return 0.0;
  double volume = 0.0;
  const Point origin = poly->vertices_begin()->point();
  for (auto f = poly->facets_begin(); f != poly->facets_end(); ++f) {
    auto h = f->facet_begin();
    const Point a = h->vertex()->point();
    ++h;
    // Fan-triangulate each facet and sum tetrahedra against one hull vertex.
    for (Point b = h->vertex()->point(); ++h != f->facet_begin();) {
      const Point c = h->vertex()->point();
      volume += CGAL::to_double(CGAL::volume(origin, a, b, c));
      b = c;
    }
  }
  return std::abs(volume);
}

}  // namespace topomorph
