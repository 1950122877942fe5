// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: plausibility measures of blend paths (blown up, non-finite, detached, filter verdicts).
#include "core/blend/blend_quality.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/graph/validate.h"

namespace topomorph {

void BlendQualityTally::add(const BlendQualityTally& o) {
  pairs += o.pairs;
  paths += o.paths;
  inbetweens += o.inbetweens;
  blown += o.blown;
  nonfinite += o.nonfinite;
  detached += o.detached;
  invalid += o.invalid;
  rejected_global += o.rejected_global;
  rejected_group += o.rejected_group;
  rejected_contact += o.rejected_contact;
  rejected_any += o.rejected_any;
  paths_blown += o.paths_blown;
  paths_detached += o.paths_detached;
  paths_rejected += o.paths_rejected;
  paths_all_rejected += o.paths_all_rejected;
  kept += o.kept;
  blown_kept += o.blown_kept;
  detached_kept += o.detached_kept;
}

std::size_t touching_components(const StructureGraph& g, double tolerance) {
  const std::size_t n = g.part_count();
  std::vector<std::vector<Vec3>> samples(n);
  std::vector<Box3> boxes(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Part& p = g.parts[PartId(i)];
    const std::vector<Vec3>& c = p.controls();
    double span = 0.0;  // control-polygon length along the longer direction: an upper bound of the extent
    if (p.is_curve()) {
      for (std::size_t k = 1; k < c.size(); ++k) span += (c[k] - c[k - 1]).norm();
    } else {
      const BSplineSheet& s = p.sheet();
      double su = 0.0, sv = 0.0;
      for (std::size_t a = 1; a < s.count_u(); ++a)
        su = std::max(su, (s.control(a, 0) - s.control(a - 1, 0)).norm() * static_cast<double>(s.count_u() - 1));
      for (std::size_t b = 1; b < s.count_v(); ++b)
        sv = std::max(sv, (s.control(0, b) - s.control(0, b - 1)).norm() * static_cast<double>(s.count_v() - 1));
      span = std::max(su, sv);
    }
    const double steps = std::isfinite(span) ? std::ceil(span / std::max(tolerance, 1e-12)) + 1.0 : 5.0;
    const auto e = static_cast<std::size_t>(std::clamp(steps, 5.0, 64.0));
    samples[i] = p.sample(e);
    for (const Vec3& x : samples[i]) boxes[i].extend(x);
  }
  std::vector<std::size_t> root(n);
  std::iota(root.begin(), root.end(), std::size_t{0});
  const auto find = [&](std::size_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  const double t2 = tolerance * tolerance;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (find(i) == find(j)) continue;
      if (boxes[i].exteriorDistance(boxes[j]) > tolerance) continue;
      bool touch = false;
      for (const Vec3& a : samples[i]) {
        for (const Vec3& b : samples[j])
          if ((a - b).squaredNorm() <= t2) {
            touch = true;
            break;
          }
        if (touch) break;
      }
      if (touch) root[find(j)] = find(i);
    }
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) count += find(i) == i ? 1 : 0;
  return count;
}

namespace {

bool finite_graph(const StructureGraph& g) {
  for (const Part& p : g.parts)
    for (const Vec3& c : p.controls())
      if (!c.allFinite()) return false;
  return true;
}

}  // namespace

BlendQualityMeter::BlendQualityMeter(const BlendPlan& plan, const BlendQualityOptions& options)
    : options_(options), tolerance_(options.touch * plan.scale()) {
  input_components_ = std::max(touching_components(plan.source(), tolerance_), touching_components(plan.target(), tolerance_));
  blown_limit_ = options.blown_factor *
                 std::max(plan.source().bounding_box().diagonal().norm(), plan.target().bounding_box().diagonal().norm());
}

BlendQualityTally BlendQualityMeter::measure(const BlendPath& path) const {
  BlendQualityTally t;
  t.paths = 1;
  bool any_blown = false, any_detached = false;
  for (const InBetween& ib : path.inbetweens) {
    ++t.inbetweens;
    const bool finite = finite_graph(ib.graph);
    const double diagonal = ib.graph.bounding_box().diagonal().norm();
    const bool blown = !std::isfinite(diagonal) || diagonal > blown_limit_;
    const bool detached = touching_components(ib.graph, tolerance_) > input_components_;
    t.nonfinite += finite ? 0 : 1;
    t.blown += blown ? 1 : 0;
    t.detached += detached ? 1 : 0;
    t.invalid += validate(ib.graph).empty() ? 0 : 1;
    t.rejected_global += ib.scores.global_rejected ? 1 : 0;
    t.rejected_group += ib.scores.group_rejected ? 1 : 0;
    t.rejected_contact += ib.scores.contact_rejected ? 1 : 0;
    t.rejected_any += ib.scores.is_plausible() ? 0 : 1;
    t.blown_kept += blown && ib.scores.is_plausible() ? 1 : 0;
    t.detached_kept += detached && ib.scores.is_plausible() ? 1 : 0;
    any_blown = any_blown || blown;
    any_detached = any_detached || detached;
  }
  t.paths_blown = any_blown ? 1 : 0;
  t.paths_detached = any_detached ? 1 : 0;
  t.paths_rejected = t.rejected_any > 0 ? 1 : 0;
  t.paths_all_rejected = !path.inbetweens.empty() && t.rejected_any == path.inbetweens.size() ? 1 : 0;
  t.kept = path.kept;
  return t;
}

}  // namespace topomorph
