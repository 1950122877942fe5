// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the common frame a pair is blended in.
#include "core/blend/blend_frame.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace topomorph {
namespace {

Vec3 bottom_centre(const StructureGraph& g) {
  const Box3 box = g.bounding_box();
  if (box.isEmpty()) return Vec3::Zero();
  return {box.center().x(), box.center().y(), box.min().z()};
}

Affine3 frame_map(const Vec3& from, const Vec3& to, int quarter_turns) {
  Affine3 map = Affine3::Identity();
  map.translate(to);
  map.rotate(Eigen::AngleAxisd(quarter_turns * std::numbers::pi / 2.0, Vec3::UnitZ()));
  map.translate(-from);
  return map;
}

}  // namespace

BlendFrame align_target_frame(const StructureGraph& source, const StructureGraph& target, const Correspondence& correspondence,
                              bool search_turns) {
  const Vec3 cs = bottom_centre(source), ct = bottom_centre(target);
  const auto pairs = correspondence.pairs();
  BlendFrame best;
  best.target_to_source = frame_map(ct, cs, 0);
  if (!search_turns || pairs.empty()) return best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int turns = 0; turns < 4; ++turns) {
    const Affine3 map = frame_map(ct, cs, turns);
    double cost = 0.0;
    for (const auto& [s, t] : pairs) {
      if (!source.parts.contains(s) || !target.parts.contains(t)) continue;
      cost += (source.parts[s].centre() - map * target.parts[t].centre()).squaredNorm();
    }
    // A turn must win clearly (1%): symmetric shapes score ties, and no turn is the default.
    if (cost < best_cost * 0.99) {
      best_cost = cost;
      best.target_to_source = map;
      best.quarter_turns = turns;
    }
  }
  return best;
}

}  // namespace topomorph
