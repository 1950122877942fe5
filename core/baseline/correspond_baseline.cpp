// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the baseline part matcher (thesis §4.4.2).
#include "core/baseline/correspond_baseline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "core/baseline/hausdorff.h"
#include "core/common/errors.h"

namespace topomorph {
namespace {

/// Cost matrix, source-major; nullopt marks a pair that may not match (kinds differ, or taken).
using CostMatrix = std::vector<std::vector<std::optional<double>>>;

std::vector<Vec3> turned_half(const std::vector<Vec3>& points) {
  // 180° about z through the origin: the frame centres every box over the origin, so this keeps
  // the shape in place and swaps its front and back.
  std::vector<Vec3> out = points;
  for (Vec3& p : out) p = Vec3(-p.x(), -p.y(), p.z());
  return out;
}

CostMatrix part_costs(const BaselineShape& source, const BaselineShape& target, bool flipped, bool same_kind) {
  CostMatrix cost(source.part_points.size(), std::vector<std::optional<double>>(target.part_points.size()));
  double largest = 0.0;
  for (PartId s : source.part_points.ids()) {
    const std::vector<Vec3> sp = flipped ? turned_half(source.part_points[s]) : source.part_points[s];
    for (PartId t : target.part_points.ids()) {
      if (same_kind && source.part_kinds[s] != target.part_kinds[t]) continue;
      const double d = hausdorff(sp, target.part_points[t]);
      cost[s.index()][t.index()] = d;
      largest = std::max(largest, d);
    }
  }
  // Normalized by the largest distance, as the authors' code does, so the threshold is relative to
  // the spread of this pair. All-zero distances (identical point-like parts) stay 0.
  for (auto& row : cost)
    for (auto& c : row)
      if (c) *c = largest > 1e-12 ? *c / largest : 0.0;
  return cost;
}

/// The smallest available cost, first in (source, target) order among equals.
bool smallest(const CostMatrix& cost, std::size_t& row, std::size_t& col, double& value) {
  value = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < cost.size(); ++i)
    for (std::size_t j = 0; j < cost[i].size(); ++j)
      if (cost[i][j] && *cost[i][j] < value) {
        value = *cost[i][j];
        row = i;
        col = j;
      }
  return std::isfinite(value);
}

}  // namespace

BaselineShape prepare_baseline_shape(const StructureGraph& graph, const BaselineOptions& options) {
  TOPOMORPH_CHECK(graph.part_count() > 0, "baseline: shape '" + graph.name + "' has no parts");
  TOPOMORPH_CHECK(options.shape_samples >= 2, "baseline: shape_samples must be at least 2");
  for (const Part& part : graph.parts)
    for (const Vec3& p : part.controls())
      TOPOMORPH_CHECK(is_finite(p),
                      "baseline: shape '" + graph.name + "', part '" + part.name + "' has a non-finite control point");

  BaselineShape shape;
  const Affine3 unit = normalization_transform(graph);
  std::vector<Vec3> samples;
  for (const Part& part : graph.parts)
    for (const Vec3& p : part.sample(options.shape_samples)) samples.push_back(unit * p);

  Affine3 turn = Affine3::Identity();
  if (options.align_by_symmetry) {
    shape.symmetry = detect_vertical_reflection(samples, options.reflection);
    if (shape.symmetry.is_symmetric) {
      // The smaller of the two turns that bring the normal onto ±x (the front/back test decides
      // the rest).
      const double a = shape.symmetry.angle;
      const double by = a <= std::numbers::pi / 2 ? -a : std::numbers::pi - a;
      turn = Affine3(Eigen::AngleAxisd(by, Vec3::UnitZ()));
    }
  }
  Affine3 frame = turn * unit;
  Box3 box;
  for (const Part& part : graph.parts)
    for (const Vec3& p : part.controls()) box.extend(frame * p);
  Affine3 recentre = Affine3::Identity();
  recentre.translate(Vec3(-box.center().x(), -box.center().y(), 0.0));
  shape.to_frame = recentre * frame;

  for (const Part& part : graph.parts) {
    std::vector<Vec3> points;
    points.reserve(part.control_count());
    for (const Vec3& p : part.controls()) points.push_back(shape.to_frame * p);
    shape.part_points.push_back(std::move(points));
    shape.part_kinds.push_back(part.kind());
  }
  for (const Part& part : graph.parts)
    for (const Vec3& p : part.sample(options.shape_samples)) shape.shape_points.push_back(shape.to_frame * p);
  return shape;
}

BaselineResult correspond_baseline(const BaselineShape& source, const BaselineShape& target, const BaselineOptions& options) {
  TOPOMORPH_CHECK(!source.part_points.empty() && !target.part_points.empty(), "baseline: a prepared shape has no parts");
  TOPOMORPH_CHECK(options.tolerance >= 0.0 && std::isfinite(options.similarity_threshold),
                  "baseline: tolerance must be >= 0 and the threshold finite");
  BaselineResult result;

  result.alignment_distance = hausdorff(source.shape_points, target.shape_points);
  if (options.choose_front_back) {
    const double turned = hausdorff(turned_half(source.shape_points), target.shape_points);
    if (turned < result.alignment_distance) {
      result.flipped = true;
      result.alignment_distance = turned;
    }
  }

  CostMatrix cost = part_costs(source, target, result.flipped, options.require_same_kind);
  const CostMatrix original = cost;
  const std::size_t ns = cost.size(), nt = ns == 0 ? 0 : cost[0].size();
  const double threshold = std::min(ns, nt) < options.small_shape_parts ? 1.0 : options.similarity_threshold;

  std::size_t r = 0, c = 0;
  double value = 0.0;
  while (smallest(cost, r, c, value) && value <= threshold) {
    // Free parts within tolerance of the chosen cost, in the chosen column (more sources) and in
    // the chosen row (more targets); the larger side wins, sources on a tie (as the code does).
    const double bound = value + options.tolerance;
    std::vector<std::size_t> more_sources, more_targets;
    for (std::size_t i = 0; i < ns; ++i)
      if (i != r && cost[i][c] && *cost[i][c] <= bound) more_sources.push_back(i);
    for (std::size_t j = 0; j < nt; ++j)
      if (j != c && cost[r][j] && *cost[r][j] <= bound) more_targets.push_back(j);
    PartMatch match{.source = {PartId(r)}, .target = {PartId(c)}};
    if (more_targets.size() > more_sources.size()) {
      for (std::size_t j : more_targets) match.target.emplace_back(j);
    } else {
      for (std::size_t i : more_sources) match.source.emplace_back(i);
    }
    for (PartId s : match.source) std::fill(cost[s.index()].begin(), cost[s.index()].end(), std::nullopt);
    for (PartId t : match.target)
      for (auto& row : cost) row[t.index()] = std::nullopt;
    std::sort(match.source.begin(), match.source.end());
    std::sort(match.target.begin(), match.target.end());
    result.correspondence.matches.push_back(std::move(match));
    result.match_costs.push_back(value);
  }

  // Energy: mean cost over implied pairs, each unmatched part costing 1 (the worst normalized cost).
  std::vector<bool> used_s(ns, false), used_t(nt, false);
  double sum = 0.0;
  std::size_t terms = 0;
  for (const auto& [s, t] : result.correspondence.pairs()) {
    sum += original[s.index()][t.index()].value_or(1.0);
    ++terms;
    used_s[s.index()] = true;
    used_t[t.index()] = true;
  }
  const auto unmatched = [](const std::vector<bool>& used) {
    return static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
  };
  const std::size_t unmatched_parts = unmatched(used_s) + unmatched(used_t);
  sum += static_cast<double>(unmatched_parts);
  terms += unmatched_parts;
  result.energy = terms == 0 ? 0.0 : sum / static_cast<double>(terms);
  return result;
}

BaselineResult correspond_baseline(const StructureGraph& source, const StructureGraph& target, const BaselineOptions& options) {
  return correspond_baseline(prepare_baseline_shape(source, options), prepare_baseline_shape(target, options), options);
}

}  // namespace topomorph
