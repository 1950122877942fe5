// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: drawing one shape.
#include "core/render/shape_drawing.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/common/errors.h"

namespace topomorph {
namespace {

struct Triangle {
  std::array<Vec3, 3> projected;  ///< pixels x, y and depth
  double depth = 0.0;
  PartId part;
  Rgb colour;
};

Rgb shaded(const Rgb& c, double intensity) {
  const auto f = [intensity](double x) { return std::clamp(x * intensity, 0.0, 1.0); };
  return {f(c.r), f(c.g), f(c.b)};
}

}  // namespace

ShapeDrawing draw_shape(const StructureGraph& graph, const IdVector<PartId, Rgb>& colours, const Viewport& viewport,
                        const ShapeDrawingOptions& options) {
  TOPOMORPH_CHECK(colours.size() == graph.part_count(), "draw_shape: one colour per part of " + graph.name + " is needed");
  TOPOMORPH_CHECK(options.tube_radius_share > 0.0, "draw_shape: tube_radius_share must be positive");
  ShapeDrawing out;
  if (graph.part_count() == 0) return out;

  const bool has_fit_box = options.fit_box && !options.fit_box->isEmpty();
  const Box3 box = has_fit_box ? *options.fit_box : graph.bounding_box();
  const double diagonal = box.isEmpty() ? 0.0 : box.diagonal().norm();
  PartSurfaceOptions surface_options = options.surface;
  surface_options.tube_radius = diagonal > 1e-9 ? options.tube_radius_share * diagonal : options.surface.tube_radius;

  IdVector<PartId, TriangleMesh> surfaces(graph.part_count());
  std::vector<Vec3> all_vertices;
  for (const PartId p : graph.parts.ids()) {
    surfaces[p] = part_surface(graph.parts[p], surface_options);
    all_vertices.insert(all_vertices.end(), surfaces[p].vertices.begin(), surfaces[p].vertices.end());
  }
  const Camera camera(options.view, has_fit_box ? box_corners(box) : all_vertices, viewport, options.margin);
  // The light comes from the upper left and in front of the viewer, in camera coordinates.
  const Vec3 light = camera.rotation().transpose() * Vec3(-0.45, 0.6, 0.66).normalized();

  std::vector<Triangle> triangles;
  for (const PartId p : graph.parts.ids()) {
    const TriangleMesh& mesh = surfaces[p];
    std::vector<Vec3> projected(mesh.vertices.size());
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) projected[v] = camera.project(mesh.vertices[v]);
    for (const auto& f : mesh.faces) {
      const Vec3& a = mesh.vertices[f[0]];
      const Vec3 n = (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a);
      const double area2 = n.norm();
      if (!(area2 > 0.0)) continue;  // degenerate (or NaN) faces have no normal and cover no pixels
      const double lit = options.ambient + options.diffuse * std::abs(n.dot(light) / area2);
      Triangle t{.projected = {projected[f[0]], projected[f[1]], projected[f[2]]}, .part = p, .colour = shaded(colours[p], lit)};
      t.depth = (t.projected[0].z() + t.projected[1].z() + t.projected[2].z()) / 3.0;
      triangles.push_back(t);
    }
  }
  // Far first; stable, so equal depths keep the (part, face) order above.
  std::stable_sort(triangles.begin(), triangles.end(), [](const Triangle& a, const Triangle& b) { return a.depth < b.depth; });

  out.triangles.reserve(triangles.size());
  for (const auto& t : triangles) {
    out.triangles.push_back(
        FilledPolygon{.points = {t.projected[0].head<2>(), t.projected[1].head<2>(), t.projected[2].head<2>()},
                      .fill = t.colour,
                      .outline_width = 0.5,
                      .outline = t.colour});
    out.triangle_part.push_back(t.part);
    out.triangle_depth.push_back(t.depth);
  }
  out.part_anchor = IdVector<PartId, Vec2>(graph.part_count(), Vec2::Zero());
  for (const PartId p : graph.parts.ids()) {
    const TriangleMesh& mesh = surfaces[p];
    const Vec3 centre = graph.parts[p].mesh && options.surface.use_meshes && !mesh.vertices.empty()
                            ? Vec3(mesh.bounding_box().center())
                            : graph.parts[p].centre();
    out.part_anchor[p] = camera.project(centre).head<2>();
    if (options.has_labels)
      out.labels.push_back(TextLabel{.position = out.part_anchor[p],
                                     .text = graph.parts[p].name,
                                     .size = options.label_size,
                                     .colour = Rgb{0.05, 0.05, 0.05},
                                     .anchor = TextAnchor::Middle,
                                     .has_halo = true});
  }
  return out;
}

void append(DrawList& list, const ShapeDrawing& drawing) {
  list.items.reserve(list.items.size() + drawing.triangles.size() + drawing.labels.size());
  for (const auto& t : drawing.triangles) list.items.emplace_back(t);
  for (const auto& l : drawing.labels) list.items.emplace_back(l);
}

}  // namespace topomorph
