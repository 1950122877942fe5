// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one part of a structural graph.
#include "core/graph/part.h"

namespace topomorph {

const std::vector<Vec3>& Part::controls() const {
  return std::visit([](const auto& g) -> const std::vector<Vec3>& { return g.controls(); }, geometry);
}

std::vector<Vec3>& Part::controls() {
  return std::visit([](auto& g) -> std::vector<Vec3>& { return g.controls(); }, geometry);
}

Vec3 Part::point(double u, double v) const {
  if (is_curve()) return curve().point(u);
  return sheet().point(u, v);
}

double Part::extent() const {
  if (is_curve()) return curve().length();
  return sheet().area();
}

std::vector<Vec3> Part::sample(std::size_t e) const {
  if (is_curve()) return curve().sample(e);
  return sheet().sample(e);
}

Box3 Part::bounding_box() const { return topomorph::bounding_box(controls()); }

void Part::transform(const Affine3& map) {
  std::visit([&](auto& g) { g.transform(map); }, geometry);
  if (mesh) mesh->transform(map);
  for (auto& s : surface_samples) s = map * s;
}

const char* to_string(PartKind kind) { return kind == PartKind::Curve ? "curve" : "sheet"; }

}  // namespace topomorph
