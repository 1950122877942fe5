// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one shape drawn into a viewport — part surfaces projected by a camera, flat-shaded by a
// fixed light and depth-sorted back to front (painter's algorithm).
#pragma once

#include <optional>
#include <vector>

#include "core/graph/structure_graph.h"
#include "core/render/camera.h"
#include "core/render/draw_list.h"
#include "core/render/part_surface.h"

namespace topomorph {

struct ShapeDrawingOptions {
  View view = View::Iso;
  double margin = 0.06;  ///< share of the viewport's smaller side left free on each edge
  /// Tube radius of curve parts as a share of the shape's bounding-box diagonal (the surface
  /// options' absolute tube_radius is replaced by it).
  double tube_radius_share = 0.012;
  PartSurfaceOptions surface{};
  bool has_labels = false;   ///< a label with each part's name at its projected centre
  double label_size = 11.0;  ///< pixels
  /// Light intensity = ambient + diffuse · |n · l|, l fixed in camera space (from the upper left,
  /// in front), so every view is lit alike; both sides of a face are lit (sheets are one-sided).
  double ambient = 0.35;
  double diffuse = 0.65;
  /// When set (and not empty), the camera is fitted to this box's corners (metres) instead of the
  /// shape's surface vertices, and the tube radius is a share of its diagonal: drawings of several
  /// shapes with one box share one scale (a blend strip shows parts growing and shrinking).
  std::optional<Box3> fit_box{};
};

/// The drawing: triangles back to front, then labels.
struct ShapeDrawing {
  std::vector<FilledPolygon> triangles;  ///< back to front
  std::vector<PartId> triangle_part;     ///< the part each triangle belongs to
  std::vector<double> triangle_depth;    ///< mean camera depth (metres, larger = nearer), ascending
  std::vector<TextLabel> labels;         ///< one per part when has_labels, in part order
  IdVector<PartId, Vec2> part_anchor;    ///< projected centre of each part (pixels)
};

/// Draws `graph` into `viewport`, part p in colours[p]. The camera is fitted to every surface
/// vertex, so the shape fills the viewport whatever the view. Deterministic: equal depths keep
/// (part, face) order.
/// \pre colours.size() == graph.part_count() (throws InvalidInput); a graph without parts gives an
///      empty drawing
[[nodiscard]] ShapeDrawing draw_shape(const StructureGraph& graph, const IdVector<PartId, Rgb>& colours, const Viewport& viewport,
                                      const ShapeDrawingOptions& options = {});

/// The drawing's triangles, then its labels, appended to `list`.
void append(DrawList& list, const ShapeDrawing& drawing);

}  // namespace topomorph
