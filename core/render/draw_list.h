// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a 2-D draw list — what every picture is made of before a canvas paints it (PNG, SVG or
// PDF alike). Pure data: no graphics library is involved until storage/cairo_canvas.h.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "core/common/math.h"

namespace topomorph {

/// A colour, each channel in [0, 1].
struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  bool operator==(const Rgb&) const = default;
};

/// A closed polygon filled with one colour. points: P × 2 pixels (x right, y down, origin top left),
/// P >= 3. A positive outline_width also strokes the boundary in `outline` (the painter's algorithm
/// strokes each triangle in its own fill colour, which hides anti-aliasing seams between neighbours).
struct FilledPolygon {
  std::vector<Vec2> points{};
  Rgb fill{};
  double outline_width = 0.0;  ///< pixels; 0 = no stroke
  Rgb outline{};
};

/// A straight line from `from` to `to` (pixels), `width` pixels wide.
struct LineSegment {
  Vec2 from = Vec2::Zero();
  Vec2 to = Vec2::Zero();
  Rgb colour{};
  double width = 1.0;
};

/// Where a label's position sits on its text's baseline.
enum class TextAnchor { Start, Middle, End };

/// One line of text; `position` is the baseline point named by `anchor` (pixels).
struct TextLabel {
  Vec2 position = Vec2::Zero();
  std::string text{};  ///< UTF-8
  double size = 12.0;  ///< font size, pixels
  Rgb colour{};        ///< fill colour of the glyphs
  TextAnchor anchor = TextAnchor::Start;
  bool is_bold = false;
  bool has_halo = false;  ///< a white outline under the glyphs, so a label stays legible over a shape
};

using DrawItem = std::variant<FilledPolygon, LineSegment, TextLabel>;

/// A picture: `width` × `height` pixels on a background, items painted in order (later on top).
struct DrawList {
  int width = 0;
  int height = 0;
  Rgb background{1.0, 1.0, 1.0};
  std::vector<DrawItem> items{};
};

/// An axis-aligned rectangle (pixels) as a filled polygon, corners clockwise from the top left.
[[nodiscard]] FilledPolygon rectangle(double x, double y, double width, double height, const Rgb& fill);

/// A disc of `radius` pixels around `centre` as a regular polygon of `sides` corners (fewer than 3 are taken as 3).
[[nodiscard]] FilledPolygon disc(const Vec2& centre, double radius, const Rgb& fill, int sides = 24);

}  // namespace topomorph
