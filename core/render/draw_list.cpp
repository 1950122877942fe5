// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: draw-list helpers.
#include "core/render/draw_list.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace topomorph {

FilledPolygon rectangle(double x, double y, double width, double height, const Rgb& fill) {
  return FilledPolygon{.points = {Vec2(x, y), Vec2(x + width, y), Vec2(x + width, y + height), Vec2(x, y + height)},
                       .fill = fill};
}

FilledPolygon disc(const Vec2& centre, double radius, const Rgb& fill, int sides) {
  FilledPolygon p{.fill = fill};
  const int n = std::max(3, sides);
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    p.points.emplace_back(centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a));
  }
  return p;
}

}  // namespace topomorph
