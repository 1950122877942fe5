// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: part colours.
#include "core/render/palette.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {

Rgb from_hsv(double h, double s, double v) {
  const double c = v * s;
  const double hp = h * 6.0;
  const double x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  if (hp < 1) {
    r = c, g = x;
  } else if (hp < 2) {
    r = x, g = c;
  } else if (hp < 3) {
    g = c, b = x;
  } else if (hp < 4) {
    g = x, b = c;
  } else if (hp < 5) {
    r = x, b = c;
  } else {
    r = c, b = x;
  }
  const double m = v - c;
  return {r + m, g + m, b + m};
}

void paint_side(IdVector<PartId, Rgb>& colours, const std::vector<PartId>& ids, const Rgb& colour, const char* side) {
  for (const PartId p : ids) {
    if (!colours.contains(p))
      throw NotFound(std::string("correspondence picture: the ") + side + " shape has no part " + std::to_string(p.value));
    colours[p] = colour;
  }
}

}  // namespace

Rgb palette_colour(std::size_t index) {
  constexpr double kGoldenFraction = 0.6180339887498949;
  // Bands of (saturation, value) cycle with a period coprime to the hue sequence's near-repeats, so
  // two parts whose hues come close (indices 13 apart, 21 apart, ...) usually differ in lightness.
  constexpr std::array<std::array<double, 2>, 3> kBands{{{0.70, 0.92}, {0.85, 0.68}, {0.45, 0.97}}};
  const double hue = std::fmod(0.02 + kGoldenFraction * static_cast<double>(index), 1.0);
  const auto& band = kBands[index % kBands.size()];
  return from_hsv(hue, band[0], band[1]);
}

IdVector<PartId, Rgb> part_colours(const StructureGraph& graph) {
  IdVector<PartId, Rgb> out(graph.part_count());
  for (const PartId p : graph.parts.ids()) out[p] = palette_colour(p.index());
  return out;
}

CorrespondenceColours correspondence_colours(const Correspondence& correspondence, const StructureGraph& source,
                                             const StructureGraph& target) {
  CorrespondenceColours out{.source = IdVector<PartId, Rgb>(source.part_count(), kUnmatchedGrey),
                            .target = IdVector<PartId, Rgb>(target.part_count(), kUnmatchedGrey),
                            .matches = join_shared_parts(correspondence).matches};
  for (std::size_t k = 0; k < out.matches.size(); ++k) {
    const Rgb colour = palette_colour(k);
    paint_side(out.source, out.matches[k].source, colour, "source");
    paint_side(out.target, out.matches[k].target, colour, "target");
  }
  return out;
}

Rgb ramp_colour(double t) {
  // Anchors chosen by eye for monotone lightness (dark → bright), so the ramp prints in grey too.
  constexpr std::array<Rgb, 5> kAnchors{Rgb{0.10, 0.07, 0.32}, Rgb{0.20, 0.30, 0.60}, Rgb{0.10, 0.56, 0.56},
                                        Rgb{0.52, 0.78, 0.32}, Rgb{0.99, 0.91, 0.28}};
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(kAnchors.size() - 1);
  const auto k = std::min(static_cast<std::size_t>(t), kAnchors.size() - 2);
  const double f = t - static_cast<double>(k);
  const Rgb& a = kAnchors[k];
  const Rgb& b = kAnchors[k + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

}  // namespace topomorph
