// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blend strip.
#include "core/render/blend_strip.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/common/errors.h"
#include "core/render/palette.h"

namespace topomorph {
namespace {

constexpr Rgb kInk{0.08, 0.08, 0.10};
constexpr Rgb kMutedInk{0.38, 0.38, 0.42};
constexpr Rgb kKeptGreen{0.13, 0.55, 0.25};
constexpr Rgb kDistinctGold{0.85, 0.60, 0.05};
constexpr Rgb kRejectedRed{0.78, 0.12, 0.12};
constexpr Rgb kCellBorder{0.85, 0.85, 0.87};
constexpr Rgb kRejectedFill{0.95, 0.95, 0.95};

TextLabel text(double x, double y, std::string s, double size, Rgb colour = kInk, TextAnchor anchor = TextAnchor::Middle,
               bool bold = false) {
  return TextLabel{
      .position = Vec2(x, y), .text = std::move(s), .size = size, .colour = colour, .anchor = anchor, .is_bold = bold};
}

std::string fixed(double v, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

void frame_lines(DrawList& list, double x, double y, double w, double h, const Rgb& colour, double width) {
  const Vec2 a(x, y), b(x + w, y), c(x + w, y + h), d(x, y + h);
  for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, d}, std::pair{d, a}})
    list.items.emplace_back(LineSegment{.from = from, .to = to, .colour = colour, .width = width});
}

std::string frame_heading(const BlendStripFrame& f) {
  switch (f.kind) {
    case StripFrameKind::Source:
      return "source  t 0";
    case StripFrameKind::Target:
      return "target  t 1";
    case StripFrameKind::Rejected:
      return f.shows_path ? "path " + std::to_string(f.path) + " #" + std::to_string(f.index) : "#" + std::to_string(f.index);
    case StripFrameKind::Kept:
      break;
  }
  std::string s = "t " + fixed(f.t, 3) + "  #" + std::to_string(f.index);
  if (f.shows_path) s = "path " + std::to_string(f.path) + "  " + s;
  return s;
}

/// "g 0.012 · s 0.000 · c 0.003" — the deviations the filters measured; "-" for an unchecked one.
std::string deviation_line(const PlausibilityScores& s) {
  const auto one = [](const char* name, bool checked, double v) {
    return std::string(name) + " " + (checked ? fixed(v, 3) : std::string("-"));
  };
  return one("g", s.global_checked, s.global_symmetry) + " · " + one("s", s.groups_checked > 0, s.group_symmetry) + " · " +
         one("c", s.contacts_checked > 0, s.contact);
}

}  // namespace

DrawList blend_strip_picture(const std::vector<BlendStripFrame>& frames, const BlendStripOptions& options) {
  TOPOMORPH_CHECK(!frames.empty(), "blend strip: no frames to draw");
  TOPOMORPH_CHECK(options.cell_width >= 80 && options.cell_height >= 100,
                  "blend strip: cells must be at least 80 × 100 pixels, got " + std::to_string(options.cell_width) + " × " +
                      std::to_string(options.cell_height));
  TOPOMORPH_CHECK(options.columns >= 1, "blend strip: at least one column is needed");

  // One colour per part name along the strip: the source's parts first.
  std::map<std::string, std::size_t> colour_of;
  const auto name_colours = [&](const StructureGraph& g) {
    for (const PartId p : g.parts.ids()) colour_of.emplace(g.parts[p].name, colour_of.size());
  };
  for (const auto& f : frames)
    if (f.kind == StripFrameKind::Source) name_colours(f.graph);
  for (const auto& f : frames) name_colours(f.graph);

  // One scale for every frame: the union of their boxes, padded for tubes and plates.
  Box3 box;
  for (const auto& f : frames)
    if (f.kind != StripFrameKind::Rejected && f.graph.part_count() > 0) box.extend(f.graph.bounding_box());
  if (!box.isEmpty()) {
    const Vec3 pad = Vec3::Constant(0.03 * box.diagonal().norm());
    box.extend(Vec3(box.min() - pad));
    box.extend(Vec3(box.max() + pad));
  }
  ShapeDrawingOptions drawing = options.drawing;
  drawing.fit_box = box;

  const std::size_t columns = std::min(options.columns, frames.size());
  const std::size_t rows = (frames.size() + columns - 1) / columns;
  const double cw = options.cell_width;
  const double ch = options.cell_height;
  const double title_band = options.title.empty() ? 8.0 : 40.0;
  const double caption_band = options.caption.empty() ? 8.0 : 20.0 * static_cast<double>(options.caption.size()) + 12.0;
  DrawList list{.width = static_cast<int>(std::ceil(cw * static_cast<double>(columns))),
                .height = static_cast<int>(std::ceil(title_band + ch * static_cast<double>(rows) + caption_band))};
  const double text_size = std::clamp(cw / 17.0, 9.0, 13.0);
  const double line = text_size + 5.0;

  for (std::size_t k = 0; k < frames.size(); ++k) {
    const BlendStripFrame& f = frames[k];
    const double x = cw * static_cast<double>(k % columns);
    const double y = title_band + ch * static_cast<double>(k / columns);
    const double shape_top = y + line + 4.0;
    const double shape_height = ch - 3.0 * line - 10.0;
    const Rgb border = f.kind == StripFrameKind::Rejected ? kRejectedRed : f.is_distinct ? kDistinctGold : kCellBorder;
    if (f.kind == StripFrameKind::Rejected) {
      list.items.emplace_back(rectangle(x + 3.0, y + 3.0, cw - 6.0, ch - 6.0, kRejectedFill));
      const double m = 0.25 * std::min(cw, shape_height);
      const Vec2 c(x + 0.5 * cw, shape_top + 0.5 * shape_height);
      list.items.emplace_back(LineSegment{.from = c + Vec2(-m, -m), .to = c + Vec2(m, m), .colour = kRejectedRed, .width = 3.0});
      list.items.emplace_back(LineSegment{.from = c + Vec2(-m, m), .to = c + Vec2(m, -m), .colour = kRejectedRed, .width = 3.0});
    } else {
      IdVector<PartId, Rgb> colours(f.graph.part_count(), kUnmatchedGrey);
      for (const PartId p : f.graph.parts.ids()) colours[p] = palette_colour(colour_of.at(f.graph.parts[p].name));
      append(list, draw_shape(f.graph, colours, Viewport{x + 4.0, shape_top, cw - 8.0, shape_height}, drawing));
    }
    frame_lines(list, x + 3.0, y + 3.0, cw - 6.0, ch - 6.0, border,
                f.is_distinct || f.kind == StripFrameKind::Rejected ? 2.5 : 1.0);
    list.items.emplace_back(text(x + 0.5 * cw, y + line, frame_heading(f), text_size, kInk, TextAnchor::Middle, true));

    const double mark_y = y + ch - 10.0;
    const double dev_y = mark_y - line;
    switch (f.kind) {
      case StripFrameKind::Source:
      case StripFrameKind::Target:
        list.items.emplace_back(text(x + 0.5 * cw, mark_y, f.graph.name, text_size, kMutedInk));
        break;
      case StripFrameKind::Rejected:
        list.items.emplace_back(
            text(x + 0.5 * cw, mark_y, "rejected by a filter", text_size, kRejectedRed, TextAnchor::Middle, true));
        break;
      case StripFrameKind::Kept: {
        list.items.emplace_back(text(x + 0.5 * cw, dev_y, deviation_line(f.scores), text_size, kMutedInk));
        const Rgb mark = f.is_distinct ? kDistinctGold : kKeptGreen;
        const std::string word = f.is_distinct ? "kept, distinct" : "kept";
        const double half_text = 0.28 * text_size * static_cast<double>(word.size());
        list.items.emplace_back(disc(Vec2(x + 0.5 * cw - half_text - 8.0, mark_y - 0.35 * text_size), 0.35 * text_size, mark));
        list.items.emplace_back(text(x + 0.5 * cw, mark_y, word, text_size, mark, TextAnchor::Middle, true));
        break;
      }
    }
  }
  if (!options.title.empty()) {
    const double size = std::min(18.0, (static_cast<double>(list.width) - 20.0) /
                                           (0.56 * static_cast<double>(std::max<std::size_t>(1, options.title.size()))));
    list.items.emplace_back(text(0.5 * list.width, 27.0, options.title, size, kInk, TextAnchor::Middle, true));
  }
  double y = title_band + ch * static_cast<double>(rows) + 18.0;
  for (const auto& c : options.caption) {
    list.items.emplace_back(text(10.0, y, c, 13.0, kMutedInk, TextAnchor::Start));
    y += 20.0;
  }
  return list;
}

}  // namespace topomorph
