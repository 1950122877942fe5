// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blend strip — the in-betweens of one blend path (or a pair's distinct ones) side by
// side at one scale, each with its time, its filter deviations and a kept / rejected mark.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/blend/plausibility.h"
#include "core/graph/structure_graph.h"
#include "core/render/draw_list.h"
#include "core/render/shape_drawing.h"

namespace topomorph {

/// What one cell of a strip shows.
enum class StripFrameKind {
  Source,    ///< the blend's source (t = 0)
  Target,    ///< the blend's target (t = 1)
  Kept,      ///< an in-between the plausibility filters kept
  Rejected,  ///< a sample the filters rejected: not stored, so drawn as an empty, crossed cell
};

struct BlendStripFrame {
  StripFrameKind kind = StripFrameKind::Kept;
  StructureGraph graph{};       ///< empty for Rejected
  std::uint32_t path = 0;       ///< the path the in-between lies on
  std::uint32_t index = 0;      ///< its sample index along the path
  double t = 0.0;               ///< global time, [0, 1] (unused for Rejected)
  PlausibilityScores scores{};  ///< deviations (metres) of the filters; Kept only
  bool is_distinct = false;     ///< among the pair's k distinct in-betweens
  bool shows_path = false;      ///< caption names the path too (strips of the distinct ones)
};

struct BlendStripOptions {
  int cell_width = 220;           ///< pixels, >= 80
  int cell_height = 250;          ///< pixels, >= 100 (the shape and 3 caption lines)
  std::size_t columns = 8;        ///< cells per row, >= 1; more frames wrap onto further rows
  ShapeDrawingOptions drawing{};  ///< its fit_box is replaced by the frames' common box
  std::string title{};
  std::vector<std::string> caption{};  ///< lines under the cells
};

/// The strip: a title band, then rows of `columns` cells in frame order, each with the shape (all
/// frames at one scale: the camera fits the union of their bounding boxes), a top line naming the
/// frame ("source", "t 0.350 · #4", "rejected #5"), a line of filter deviations (global symmetry,
/// group symmetry, contact) and a mark: green "kept", gold "distinct", red cross "rejected".
/// Parts are coloured by name: the source's part order first, then new names in order of
/// appearance, so a part keeps its colour along the strip. Deterministic.
/// \throw InvalidInput when there are no frames or a size / column count is out of range
[[nodiscard]] DrawList blend_strip_picture(const std::vector<BlendStripFrame>& frames, const BlendStripOptions& options = {});

}  // namespace topomorph
