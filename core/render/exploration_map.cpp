// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the exploration map picture.
#include "core/render/exploration_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/errors.h"
#include "core/render/palette.h"

namespace topomorph {
namespace {

constexpr Rgb kInk{0.08, 0.08, 0.10};
constexpr Rgb kMutedInk{0.38, 0.38, 0.42};
constexpr Rgb kEdge{0.72, 0.74, 0.80};
constexpr Rgb kFrameGrey{0.80, 0.80, 0.82};
constexpr Rgb kMedoidFrame{0.10, 0.10, 0.12};

void outline(DrawList& list, double x, double y, double w, double h, const Rgb& colour, double width) {
  const Vec2 a(x, y), b(x + w, y), c(x + w, y + h), d(x, y + h);
  for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, d}, std::pair{d, a}})
    list.items.emplace_back(LineSegment{.from = from, .to = to, .colour = colour, .width = width});
}

}  // namespace

DrawList exploration_map_picture(const std::vector<double>& points,
                                 const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges,
                                 const std::vector<StructureGraph>& shapes, const ExplorationMapOptions& options) {
  TOPOMORPH_CHECK(options.width >= 200 && options.height >= 200,
                  "exploration map: the picture must be at least 200 × 200 pixels, got " + std::to_string(options.width) + " × " +
                      std::to_string(options.height));
  TOPOMORPH_CHECK(!points.empty() && points.size() % 2 == 0, "exploration map: points must hold n >= 1 rows of (x, y)");
  const std::size_t n = points.size() / 2;
  for (std::size_t k = 0; k < points.size(); ++k)
    TOPOMORPH_CHECK(std::isfinite(points[k]), "exploration map: the point of shape " + std::to_string(k / 2) + " is not finite");
  TOPOMORPH_CHECK(shapes.empty() || shapes.size() == n, "exploration map: one shape per point is needed");
  TOPOMORPH_CHECK(options.names.empty() || options.names.size() == n, "exploration map: one name per point is needed");
  TOPOMORPH_CHECK(options.groups.empty() || options.groups.size() == n, "exploration map: one group per point is needed");
  for (const auto& [a, b] : edges)
    TOPOMORPH_CHECK(a < n && b < n, "exploration map: edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                        ") names a shape >= " + std::to_string(n));
  for (const std::uint32_t m : options.medoids)
    TOPOMORPH_CHECK(m < n, "exploration map: medoid " + std::to_string(m) + " is not a shape (n = " + std::to_string(n) + ")");

  DrawList list{.width = options.width, .height = options.height};
  const double w = options.width;
  const double h = options.height;
  const double top = options.title.empty() ? 12.0 : 44.0;
  const double bottom = 12.0 + 20.0 * static_cast<double>(options.caption.size());
  const double plot_side = std::max(20.0, std::min(w - 24.0, h - top - bottom));
  const double thumb = options.thumbnail_size > 0.0
                           ? options.thumbnail_size
                           : std::clamp(0.8 * plot_side / std::sqrt(static_cast<double>(n)), 28.0, 120.0);
  // The plot area, inset by half a thumbnail so every thumbnail stays inside the picture.
  const double inner_x = 12.0 + 0.5 * thumb;
  const double inner_y = top + 0.5 * thumb + 14.0;
  const double inner_w = std::max(1.0, w - 24.0 - thumb);
  const double inner_h = std::max(1.0, h - top - bottom - thumb - 14.0);

  double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
  for (std::size_t i = 0; i < n; ++i) {
    lo_x = std::min(lo_x, points[2 * i]);
    hi_x = std::max(hi_x, points[2 * i]);
    lo_y = std::min(lo_y, points[2 * i + 1]);
    hi_y = std::max(hi_y, points[2 * i + 1]);
  }
  // A flat direction (all points on a line, or at one spot) leaves the other to set the scale.
  const double scale = std::min(inner_w / std::max(hi_x - lo_x, 1e-12), inner_h / std::max(hi_y - lo_y, 1e-12));
  const double used_w = (hi_x - lo_x) * scale;
  const double used_h = (hi_y - lo_y) * scale;
  const auto at = [&](std::size_t i) {
    // y up in the embedding, down in the picture.
    return Vec2(inner_x + 0.5 * (inner_w - used_w) + (points[2 * i] - lo_x) * scale,
                inner_y + 0.5 * (inner_h - used_h) + (hi_y - points[2 * i + 1]) * scale);
  };

  for (const auto& [a, b] : edges)
    list.items.emplace_back(LineSegment{.from = at(a), .to = at(b), .colour = kEdge, .width = 1.2});

  std::vector<bool> is_medoid(n, false);
  for (const std::uint32_t m : options.medoids) is_medoid[m] = true;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i)
    if (!is_medoid[i]) order.push_back(i);
  for (std::size_t i = 0; i < n; ++i)
    if (is_medoid[i]) order.push_back(i);

  for (const std::size_t i : order) {
    const Vec2 c = at(i);
    const Rgb group_colour = options.groups.empty() ? kFrameGrey : palette_colour(options.groups[i]);
    if (shapes.empty()) {
      list.items.emplace_back(disc(c, is_medoid[i] ? 7.0 : 5.0, group_colour));
      if (is_medoid[i]) list.items.emplace_back(disc(c, 2.5, kMedoidFrame));
    } else {
      const double x = c.x() - 0.5 * thumb;
      const double y = c.y() - 0.5 * thumb;
      list.items.emplace_back(rectangle(x, y, thumb, thumb, Rgb{1.0, 1.0, 1.0}));
      const StructureGraph& g = shapes[i];
      append(list, draw_shape(g, part_colours(g), Viewport{x + 2.0, y + 2.0, thumb - 4.0, thumb - 4.0}, options.drawing));
      outline(list, x, y, thumb, thumb, group_colour, 2.0);
      if (is_medoid[i]) outline(list, x - 2.5, y - 2.5, thumb + 5.0, thumb + 5.0, kMedoidFrame, 2.5);
    }
    if (is_medoid[i] && !options.names.empty())
      list.items.emplace_back(TextLabel{.position = Vec2(c.x(), c.y() - 0.5 * (shapes.empty() ? 16.0 : thumb) - 6.0),
                                        .text = options.names[i],
                                        .size = 12.0,
                                        .colour = kInk,
                                        .anchor = TextAnchor::Middle,
                                        .is_bold = true,
                                        .has_halo = true});
  }

  if (!options.title.empty()) {
    const double size = std::min(18.0, (w - 20.0) / (0.56 * static_cast<double>(options.title.size())));
    list.items.emplace_back(TextLabel{.position = Vec2(0.5 * w, 28.0),
                                      .text = options.title,
                                      .size = size,
                                      .colour = kInk,
                                      .anchor = TextAnchor::Middle,
                                      .is_bold = true});
  }
  double y = h - bottom + 16.0;
  for (const auto& line : options.caption) {
    list.items.emplace_back(TextLabel{.position = Vec2(12.0, y), .text = line, .size = 13.0, .colour = kMutedInk});
    y += 20.0;
  }
  return list;
}

}  // namespace topomorph
