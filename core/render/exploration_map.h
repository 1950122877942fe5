// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the exploration map picture — a collection's 2-D embedding (classical MDS of its
// distances) with the map's Delaunay edges and a small drawing of every shape at its point.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/graph/structure_graph.h"
#include "core/render/draw_list.h"
#include "core/render/shape_drawing.h"

namespace topomorph {

struct ExplorationMapOptions {
  int width = 1200;   ///< pixels, >= 200
  int height = 1000;  ///< pixels, >= 200
  /// Side of each shape's thumbnail, pixels; 0 = chosen from the point count (about 0.8 × the plot
  /// side / √n, within [28, 120]).
  double thumbnail_size = 0.0;
  ShapeDrawingOptions drawing{};
  std::string title{};
  std::vector<std::string> names{};  ///< per shape; medoids are labelled with theirs
  /// Per shape, a group (cluster or category) number: its thumbnail frame is palette_colour(group).
  /// Empty = every frame grey.
  std::vector<std::uint32_t> groups{};
  std::vector<std::uint32_t> medoids{};  ///< shapes drawn with a thick dark frame and their name
  std::vector<std::string> caption{};    ///< lines under the map (stress, edge threshold, ...)
};

/// The map: `points` (n × 2, row-major, any unit — fitted to the plot keeping the aspect ratio)
/// with `edges` (a, b) as light lines under n thumbnails, shape i = shapes[i] in its part colours,
/// centred at its point; shapes later in the order on top, medoids last. With `shapes` empty
/// every shape is a dot instead.
/// \pre points.size() == 2n, n >= 1, finite; edges name shapes < n; shapes, names and groups
///      empty or of size n; medoids < n (throws InvalidInput)
[[nodiscard]] DrawList exploration_map_picture(const std::vector<double>& points,
                                               const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges,
                                               const std::vector<StructureGraph>& shapes,
                                               const ExplorationMapOptions& options = {});

}  // namespace topomorph
