// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: picture layouts.
#include "core/render/pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>

#include "core/collection/shape_clusters.h"
#include "core/common/errors.h"
#include "core/render/palette.h"

namespace topomorph {
namespace {

constexpr Rgb kInk{0.08, 0.08, 0.10};
constexpr Rgb kMutedInk{0.35, 0.35, 0.38};
constexpr Rgb kMissingCell{0.86, 0.86, 0.86};
constexpr double kTitleSize = 18.0;
constexpr double kTextSize = 14.0;
/// Rough advance of one character of a sans-serif font, as a share of its size: enough to keep
/// lists within their half of a picture (the canvas measures nothing in core).
constexpr double kCharAdvance = 0.56;

TextLabel text(double x, double y, std::string s, double size, TextAnchor anchor = TextAnchor::Start, bool bold = false,
               Rgb colour = kInk) {
  return TextLabel{
      .position = Vec2(x, y), .text = std::move(s), .size = size, .colour = colour, .anchor = anchor, .is_bold = bold};
}

/// "label: a b c", cut with "… (+k more)" to about `max_chars` characters.
std::string name_list(const std::string& label, const std::vector<std::string>& names, double max_chars) {
  std::string out = label + ":";
  if (names.empty()) return out + " none";
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string more = " … (+" + std::to_string(names.size() - k) + " more)";
    if (static_cast<double>(out.size() + 1 + names[k].size()) > max_chars - static_cast<double>(more.size()) &&
        k + 1 < names.size()) {
      return out + more;
    }
    out += " " + names[k];
  }
  return out;
}

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

void check_size(int width, int height, int least, const char* what) {
  TOPOMORPH_CHECK(width >= least && height >= least, std::string(what) + ": the picture must be at least " +
                                                         std::to_string(least) + " × " + std::to_string(least) + " pixels, got " +
                                                         std::to_string(width) + " × " + std::to_string(height));
}

/// Leaf order of a SciPy-layout dendrogram: left child (a) before right child (b), from the root.
std::vector<std::size_t> leaf_order(const std::vector<DendrogramMerge>& merges, std::size_t n) {
  std::vector<std::size_t> order;
  if (merges.empty()) {
    order.resize(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    return order;
  }
  std::vector<std::size_t> stack{n + merges.size() - 1};
  while (!stack.empty()) {
    const std::size_t node = stack.back();
    stack.pop_back();
    if (node < n) {
      order.push_back(node);
      continue;
    }
    const DendrogramMerge& m = merges[node - n];
    stack.push_back(m.b);
    stack.push_back(m.a);
  }
  return order;
}

}  // namespace

DrawList shape_picture(const StructureGraph& graph, const ShapePictureOptions& options) {
  check_size(options.width, options.height, 64, "shape picture");
  DrawList list{.width = options.width, .height = options.height};
  const double title_band = std::min(40.0, 0.1 * options.height);
  const Viewport viewport{0.0, title_band, static_cast<double>(options.width), options.height - title_band};
  append(list, draw_shape(graph, part_colours(graph), viewport, options.drawing));
  const std::string title = options.title.empty() ? graph.name : options.title;
  list.items.emplace_back(
      text(0.5 * options.width, 0.7 * title_band, title, std::min(kTitleSize, 0.6 * title_band), TextAnchor::Middle, true));
  return list;
}

DrawList correspondence_picture(const StructureGraph& source, const StructureGraph& target, const Correspondence& correspondence,
                                const CorrespondencePictureOptions& options) {
  check_size(options.width, options.height, 128, "correspondence picture");
  const CorrespondenceColours colours = correspondence_colours(correspondence, source, target);
  DrawList list{.width = options.width, .height = options.height};
  const double w = options.width;
  const double h = options.height;
  const double title_band = 40.0;
  const double line = 22.0;
  const double bottom_band = line * static_cast<double>(1 + options.caption.size()) + 12.0;
  const double half = 0.5 * w;
  const double shape_height = std::max(16.0, h - title_band - bottom_band);
  append(list, draw_shape(source, colours.source, Viewport{0.0, title_band, half, shape_height}, options.drawing));
  append(list, draw_shape(target, colours.target, Viewport{half, title_band, half, shape_height}, options.drawing));
  list.items.emplace_back(
      LineSegment{.from = Vec2(half, 10.0), .to = Vec2(half, title_band + shape_height), .colour = Rgb{0.85, 0.85, 0.85}});
  list.items.emplace_back(text(0.5 * half, 28.0, "source: " + source.name, kTitleSize, TextAnchor::Middle, true));
  list.items.emplace_back(text(1.5 * half, 28.0, "target: " + target.name, kTitleSize, TextAnchor::Middle, true));

  std::vector<std::string> lost_source;
  for (const PartId p : unmatched_source(correspondence, source)) lost_source.push_back(source.parts[p].name);
  std::vector<std::string> lost_target;
  for (const PartId p : unmatched_target(correspondence, target)) lost_target.push_back(target.parts[p].name);
  const double max_chars = (half - 24.0) / (kCharAdvance * kTextSize);
  double y = title_band + shape_height + line - 4.0;
  list.items.emplace_back(
      text(12.0, y, name_list("unmatched", lost_source, max_chars), kTextSize, TextAnchor::Start, false, kMutedInk));
  list.items.emplace_back(
      text(half + 12.0, y, name_list("unmatched", lost_target, max_chars), kTextSize, TextAnchor::Start, false, kMutedInk));
  for (const auto& caption : options.caption) {
    y += line;
    list.items.emplace_back(text(0.5 * w, y, caption, kTextSize, TextAnchor::Middle));
  }
  return list;
}

std::vector<std::size_t> heatmap_order(const DistanceMatrix& d, const std::vector<std::string>& groups) {
  const std::size_t n = d.size();
  TOPOMORPH_CHECK(groups.empty() || groups.size() == n, "heatmap_order: one group per shape is needed");
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (!groups.empty()) {
    std::map<std::string, std::size_t> rank;
    for (const auto& g : groups) rank.emplace(g, rank.size());
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank[groups[a]] < rank[groups[b]]; });
    return order;
  }
  if (n < 3 || !d.largest_finite()) return order;
  return leaf_order(cluster_shapes(symmetrized(d), {.cut = ClusterCut::Count, .count = 1}).dendrogram, n);
}

DrawList heatmap_picture(const DistanceMatrix& d, const std::vector<std::size_t>& order, const HeatmapPictureOptions& options) {
  check_size(options.width, options.height, 200, "heatmap");
  const std::size_t n = d.size();
  TOPOMORPH_CHECK(n >= 1, "heatmap: the matrix is empty");
  TOPOMORPH_CHECK(order.size() == n, "heatmap: the order must name every shape once");
  std::vector<bool> seen(n, false);
  for (const std::size_t i : order) {
    TOPOMORPH_CHECK(i < n && !seen[i], "heatmap: the order must be a permutation of the shape indices");
    seen[i] = true;
  }
  TOPOMORPH_CHECK(options.names.empty() || options.names.size() == n, "heatmap: one name per shape is needed");
  TOPOMORPH_CHECK(options.groups.empty() || options.groups.size() == n, "heatmap: one group per shape is needed");

  DrawList list{.width = options.width, .height = options.height};
  const double w = options.width;
  const double h = options.height;
  const double top = 56.0;
  const double bar_band = 110.0;
  const double left_guess = options.names.empty() && options.groups.empty() ? 20.0 : 140.0;
  const double side = std::max(16.0, std::min(w - left_guess - bar_band, h - top - 20.0));
  const double cell = side / static_cast<double>(n);
  const bool show_names = !options.names.empty() && cell >= 9.0;
  const double left = left_guess;

  // Range of the finite off-diagonal values.
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j && !d.is_missing(i, j)) {
        lo = std::min(lo, d(i, j));
        hi = std::max(hi, d(i, j));
      }
  const bool has_values = lo <= hi;
  const double span = has_values && hi > lo ? hi - lo : 1.0;

  // At most kMaxCells × kMaxCells rectangles: larger matrices show the mean of each block (so 10⁴
  // shapes stay a picture of a few hundred thousand items, not 10⁸).
  constexpr std::size_t kMaxCells = 400;
  const std::size_t bins = std::min(n, kMaxCells);
  const auto bin_of = [&](std::size_t position) { return position * bins / n; };
  std::vector<double> sum(bins * bins, 0.0);
  std::vector<std::size_t> count(bins * bins, 0);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const std::size_t i = order[a];
      const std::size_t j = order[b];
      if (i == j || d.is_missing(i, j)) continue;
      const std::size_t k = bin_of(a) * bins + bin_of(b);
      sum[k] += d(i, j);
      ++count[k];
    }
  const double bin_size = side / static_cast<double>(bins);
  for (std::size_t r = 0; r < bins; ++r)
    for (std::size_t c = 0; c < bins; ++c) {
      const std::size_t k = r * bins + c;
      Rgb colour = kMissingCell;
      if (count[k] > 0) colour = ramp_colour((sum[k] / static_cast<double>(count[k]) - lo) / span);
      if (r == c && bins == n) colour = ramp_colour(0.0);
      list.items.emplace_back(rectangle(left + static_cast<double>(c) * bin_size, top + static_cast<double>(r) * bin_size,
                                        bin_size + 0.02, bin_size + 0.02, colour));
    }

  // Group boundaries and names.
  if (!options.groups.empty()) {
    std::size_t start = 0;
    for (std::size_t a = 1; a <= n; ++a) {
      if (a < n && options.groups[order[a]] == options.groups[order[start]]) continue;
      const double from = static_cast<double>(start) * cell;
      const double to = static_cast<double>(a) * cell;
      if (a < n) {
        list.items.emplace_back(
            LineSegment{.from = Vec2(left, top + to), .to = Vec2(left + side, top + to), .colour = Rgb{1, 1, 1}, .width = 1.5});
        list.items.emplace_back(
            LineSegment{.from = Vec2(left + to, top), .to = Vec2(left + to, top + side), .colour = Rgb{1, 1, 1}, .width = 1.5});
      }
      const std::string& g = options.groups[order[start]];
      list.items.emplace_back(text(left + 0.5 * (from + to), top - 8.0, g, 12.0, TextAnchor::Middle, true));
      if (!show_names) list.items.emplace_back(text(left - 8.0, top + 0.5 * (from + to) + 4.0, g, 12.0, TextAnchor::End, true));
      start = a;
    }
  }
  if (show_names) {
    const double size = std::min(12.0, cell - 1.0);
    for (std::size_t a = 0; a < n; ++a)
      list.items.emplace_back(text(left - 6.0, top + (static_cast<double>(a) + 0.5) * cell + 0.35 * size, options.names[order[a]],
                                   size, TextAnchor::End, false, kMutedInk));
  }

  // Colour bar: the largest value at the top.
  const double bar_x = left + side + 24.0;
  constexpr int kBarSteps = 64;
  for (int s = 0; s < kBarSteps; ++s) {
    const double t = 1.0 - (s + 0.5) / kBarSteps;
    list.items.emplace_back(rectangle(bar_x, top + s * side / kBarSteps, 18.0, side / kBarSteps + 0.02, ramp_colour(t)));
  }
  if (has_values) {
    list.items.emplace_back(text(bar_x + 24.0, top + 10.0, number(hi), 12.0));
    list.items.emplace_back(text(bar_x + 24.0, top + 0.5 * side + 4.0, number(0.5 * (lo + hi)), 12.0));
    list.items.emplace_back(text(bar_x + 24.0, top + side, number(lo), 12.0));
  } else {
    list.items.emplace_back(text(bar_x + 24.0, top + 0.5 * side, "no values", 12.0));
  }
  // A long title shrinks to fit the width rather than being cut at the edges.
  const double title_size =
      std::min(kTitleSize, (w - 20.0) / (kCharAdvance * static_cast<double>(std::max<std::size_t>(1, options.title.size()))));
  list.items.emplace_back(text(0.5 * w, 24.0, options.title, title_size, TextAnchor::Middle, true));
  return list;
}

}  // namespace topomorph
