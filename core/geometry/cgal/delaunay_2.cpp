// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: planar Delaunay triangulation through CGAL.
#include "core/geometry/cgal/delaunay_2.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <numeric>
#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using Point = Kernel::Point_2;
}  // namespace

DelaunayEdges delaunay_edges(const std::vector<Vec2>& points) {
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i)
    TOPOMORPH_CHECK(points[i].allFinite(), "delaunay_edges: point " + std::to_string(i) + " is not finite");
  DelaunayEdges out;
  out.representative.resize(n);
  // Coincident points are merged before CGAL sees them, so which index represents them is ours to
  // define (the lowest), not an accident of CGAL's insertion order.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Vec2 &p = points[a], &q = points[b];
    return p.x() < q.x() || (p.x() == q.x() && (p.y() < q.y() || (p.y() == q.y() && a < b)));
  });
  std::vector<std::pair<Point, std::size_t>> distinct;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    if (k > 0 && points[i] == points[order[k - 1]]) {
      out.representative[i] = out.representative[order[k - 1]];
      continue;
    }
    out.representative[i] = i;
    distinct.emplace_back(Point(points[i].x(), points[i].y()), i);
  }
  if (distinct.size() < 2) return out;
  const Delaunay triangulation(distinct.begin(), distinct.end());
  for (auto e = triangulation.finite_edges_begin(); e != triangulation.finite_edges_end(); ++e) {
    const auto face = e->first;
    const int index = e->second;
    std::size_t a = face->vertex(Delaunay::cw(index))->info();
    std::size_t b = face->vertex(Delaunay::ccw(index))->info();
    if (a > b) std::swap(a, b);
    out.edges.emplace_back(a, b);
  }
  std::sort(out.edges.begin(), out.edges.end());
  out.edges.erase(std::unique(out.edges.begin(), out.edges.end()), out.edges.end());
  return out;
}

}  // namespace topomorph
