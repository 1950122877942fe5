// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: draw-list helpers.
#include "core/render/draw_list.h"

namespace topomorph {

FilledPolygon rectangle(double x, double y, double width, double height, const Rgb& fill) {
  return FilledPolygon{.points = {Vec2(x, y), Vec2(x + width, y), Vec2(x + width, y + height), Vec2(x, y + height)},
                       .fill = fill};
}

}  // namespace topomorph
