// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the picture layouts — one shape; two shapes side by side coloured by a correspondence,
// with a caption; a distance-matrix heatmap with a colour bar.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/collection/distance_matrix.h"
#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"
#include "core/render/draw_list.h"
#include "core/render/shape_drawing.h"

namespace topomorph {

struct ShapePictureOptions {
  int width = 800;   ///< pixels, >= 64
  int height = 800;  ///< pixels, >= 64
  ShapeDrawingOptions drawing{};
  std::string title{};  ///< drawn at the top; empty = the graph's name
};

/// One shape, each part in its palette colour (part_colours), the title above it.
/// \throw InvalidInput when the size is below 64 × 64 pixels
[[nodiscard]] DrawList shape_picture(const StructureGraph& graph, const ShapePictureOptions& options = {});

struct CorrespondencePictureOptions {
  int width = 1400;  ///< pixels, >= 128
  int height = 760;  ///< pixels, >= 128
  ShapeDrawingOptions drawing{};
  std::vector<std::string> caption{};  ///< lines under the pictures (energy, direction, ...)
};

/// Source on the left, target on the right, both in one view; match k of join_shared_parts() in
/// palette_colour(k) on both sides (split and merge members share it), unmatched parts in
/// kUnmatchedGrey and listed by name under their shape, then the caption lines.
/// \throw InvalidInput when the size is too small; NotFound when a match names a missing part
[[nodiscard]] DrawList correspondence_picture(const StructureGraph& source, const StructureGraph& target,
                                              const Correspondence& correspondence,
                                              const CorrespondencePictureOptions& options = {});

struct HeatmapPictureOptions {
  int width = 900;   ///< pixels, >= 200
  int height = 800;  ///< pixels, >= 200
  std::string title{};
  std::vector<std::string> names{};   ///< per shape (matrix index); drawn beside rows when they fit
  std::vector<std::string> groups{};  ///< per shape, its category or cluster name; empty = none
};

/// The order rows and columns are shown in: by group (groups in order of first appearance, shapes
/// within a group in index order) when `groups` is given, else the leaf order of the
/// average-linkage dendrogram (shape_clusters) when n >= 3, else index order.
/// \pre groups empty or groups.size() == d.size() (throws InvalidInput)
[[nodiscard]] std::vector<std::size_t> heatmap_order(const DistanceMatrix& d, const std::vector<std::string>& groups);

/// The matrix as coloured cells in `order` (ramp_colour from the smallest to the largest finite
/// off-diagonal value; missing cells light grey), lines between groups with their names, a
/// colour bar with its range on the right, and the title.
/// \pre order is a permutation of 0 .. n−1, n >= 1; names / groups empty or of size n
/// \throw InvalidInput otherwise
[[nodiscard]] DrawList heatmap_picture(const DistanceMatrix& d, const std::vector<std::size_t>& order,
                                       const HeatmapPictureOptions& options = {});

}  // namespace topomorph
