// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: coverage completion of unmatched target parts.
#include "core/geotopo/cover_unmatched.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection §5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a;  // degenerate triangle: its corner is as good as any point
  return a + (vb / denom) * ab + (vc / denom) * ac;
}

Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return a;
  return a + std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) * ab;
}

// A part's abstraction as a fine sample grid (a polyline for a curve, a triangulated grid for a
// sheet); distances are to the grid cells around the nearest grid point, which on these smooth
// parts is the closest point to well under a millimetre at unit height, at a fraction of the cost
// of a spline projection.
class FineSurface {
 public:
  static constexpr std::size_t kCurveSamples = 33;
  static constexpr std::size_t kSheetSamples = 17;

  explicit FineSurface(const Part& part)
      : points_(part.sample(part.is_curve() ? kCurveSamples : kSheetSamples)), side_(part.is_curve() ? 0 : kSheetSamples) {}

  [[nodiscard]] double distance(const Vec3& p) const {
    std::size_t k = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < points_.size(); ++i)
      if (const double d = (points_[i] - p).squaredNorm(); d < best) {
        best = d;
        k = i;
      }
    if (side_ == 0) {  // polyline: the two segments at the nearest point
      if (k > 0) best = std::min(best, (closest_on_segment(p, points_[k - 1], points_[k]) - p).squaredNorm());
      if (k + 1 < points_.size()) best = std::min(best, (closest_on_segment(p, points_[k], points_[k + 1]) - p).squaredNorm());
      return std::sqrt(best);
    }
    const std::size_t i = k / side_, j = k % side_;  // u-major grid
    for (std::size_t a = i > 0 ? i - 1 : i; a <= i && a + 1 < side_; ++a)
      for (std::size_t b = j > 0 ? j - 1 : j; b <= j && b + 1 < side_; ++b) {
        const Vec3& p00 = points_[a * side_ + b];
        const Vec3& p01 = points_[a * side_ + b + 1];
        const Vec3& p10 = points_[(a + 1) * side_ + b];
        const Vec3& p11 = points_[(a + 1) * side_ + b + 1];
        best = std::min(best, (closest_on_triangle(p, p00, p10, p11) - p).squaredNorm());
        best = std::min(best, (closest_on_triangle(p, p00, p11, p01) - p).squaredNorm());
      }
    return std::sqrt(best);
  }

 private:
  std::vector<Vec3> points_;
  std::size_t side_;  // grid side for sheets, 0 for curves
};

// Maps points of one prepared shape onto another's box: box-relative coordinates are kept (flat
// axes map to the middle).
struct BoxMap {
  Box3 from, to;
  [[nodiscard]] Vec3 operator()(const Vec3& p) const {
    Vec3 q;
    for (int k = 0; k < 3; ++k) {
      const double size = from.max()[k] - from.min()[k];
      const double u = size > 1e-9 ? (p[k] - from.min()[k]) / size : 0.5;
      q[k] = to.min()[k] + u * (to.max()[k] - to.min()[k]);
    }
    return q;
  }
};

}  // namespace

std::vector<std::pair<PartId, PartId>> cover_unmatched_targets(const ShapeSamples& source, const ShapeSamples& target,
                                                               std::span<const PartId> unmatched, double max_distance) {
  std::vector<std::pair<PartId, PartId>> out;
  if (max_distance <= 0.0) return out;
  const BoxMap onto_source{target.graph().bounding_box(), source.graph().bounding_box()};
  const double max_single = 2.5 * max_distance;
  std::vector<Vec3> mapped;
  std::vector<std::optional<FineSurface>> fine(source.graph().parts.size());  // built on first use
  for (const PartId t : unmatched) {
    mapped.clear();
    for (const Vec3& x : target.original_samples(t)) mapped.push_back(onto_source(x));
    if (mapped.empty()) continue;
    Box3 reach;
    for (const Vec3& q : mapped) reach.extend(q);
    PartId best;
    double best_mean = max_distance;
    for (const PartId s : source.graph().parts.ids()) {
      const Part& part = source.graph().parts[s];
      // Cheap reject: the part's box must come within max_single of every mapped sample.
      const Box3 box = part.bounding_box();
      if (box.exteriorDistance(reach) > max_single) continue;
      if (std::any_of(mapped.begin(), mapped.end(), [&](const Vec3& q) { return box.exteriorDistance(q) > max_single; }))
        continue;
      std::optional<FineSurface>& surface = fine[s.index()];
      if (!surface) surface.emplace(part);
      double sum = 0.0;
      bool rejected = false;
      for (const Vec3& q : mapped) {
        const double d = surface->distance(q);
        sum += d;
        if (d > max_single || sum > best_mean * static_cast<double>(mapped.size())) {
          rejected = true;
          break;
        }
      }
      if (rejected) continue;
      const double mean = sum / static_cast<double>(mapped.size());
      if (mean <= best_mean) {
        best_mean = mean;
        best = s;
      }
    }
    if (best.is_valid()) out.emplace_back(best, t);
  }
  return out;
}

namespace {

// The mean distance of `points` to `part` when every point is within `max_single` of it and the
// mean at most `limit`; nullopt otherwise (the test of cover_unmatched_targets).
std::optional<double> covering_mean(const std::vector<Vec3>& points, const Part& part, std::optional<FineSurface>& surface,
                                    double limit, double max_single) {
  if (points.empty()) return std::nullopt;
  const Box3 box = part.bounding_box();
  if (std::any_of(points.begin(), points.end(), [&](const Vec3& q) { return box.exteriorDistance(q) > max_single; }))
    return std::nullopt;
  if (!surface) surface.emplace(part);
  double sum = 0.0;
  for (const Vec3& q : points) {
    const double d = surface->distance(q);
    sum += d;
    if (d > max_single || sum > limit * static_cast<double>(points.size())) return std::nullopt;
  }
  return sum / static_cast<double>(points.size());
}

// Whether a box is centred on the mirror plane `plane` across axis k, within 5 % of the shape's
// extent along k.
bool centred_on(const Box3& box, int k, double plane, double extent) {
  return std::abs(box.center()[k] - plane) <= 0.05 * extent;
}

// A two-member reflection group centred on the mirror plane (a left / right pair) whose members
// keep their shape when folded onto the plane: each reaches no farther across the plane than along
// it (a wheel, a fin, a V-tail's fin; not a wing or a stabilizer, which fold into a line that lies
// on whatever runs along the plane).
bool is_mirror_pair(const SearchGroup& g, const StructureGraph& graph, int k, double plane, double extent) {
  if (g.kind != SymmetryKind::Reflection || g.members.size() != 2 || !centred_on(g.box, k, plane, extent)) return false;
  return std::all_of(g.members.begin(), g.members.end(), [&](PartId p) {
    const Vec3 size = graph.parts[p].bounding_box().sizes();
    return size[k] <= std::max(size[(k + 1) % 3], size[(k + 2) % 3]);
  });
}

}  // namespace

std::vector<std::pair<PartId, PartId>> cover_unmatched_by_reflection(const ShapeSamples& source, const ShapeSamples& target,
                                                                     std::span<const PartId> unmatched, double max_distance) {
  std::vector<std::pair<PartId, PartId>> out;
  const int k = source.mirror_axis();
  if (max_distance <= 0.0 || k < 0 || k != target.mirror_axis()) return out;
  const Box3 source_box = source.graph().bounding_box(), target_box = target.graph().bounding_box();
  const BoxMap onto_source{target_box, source_box};
  const double source_plane = source_box.center()[k], target_plane = target_box.center()[k];
  const double source_extent = source_box.sizes()[k], target_extent = target_box.sizes()[k];
  const double max_single = 2.5 * max_distance;
  std::vector<std::optional<FineSurface>> fine(source.graph().parts.size());
  std::vector<std::optional<FineSurface>> folded(source.graph().parts.size());
  std::vector<std::optional<Part>> folded_part(source.graph().parts.size());
  std::vector<Vec3> mapped;
  // The cover test both ways: `part`'s samples on the target part too (mapped onto the source box,
  // folded when `fold`), so a long single part (a fuselage) does not take a short folded pair (the
  // engines) that lies along it, nor a folded strip (a T-tail's stabilizers) a fin it lies on.
  const auto covers_back = [&](const Part& part, const Part& target_part, bool fold) {
    Part mapped_target = target_part;
    for (Vec3& c : mapped_target.controls()) {
      if (fold) c[k] = target_plane;
      c = onto_source(c);
    }
    std::optional<FineSurface> surface;
    return covering_mean(part.sample(source.samples_per_direction()), mapped_target, surface, max_distance, max_single)
        .has_value();
  };
  for (const PartId t : unmatched) {
    const SearchGroup& tg = target.groups()[target.group_of(t)];
    const Part& tpart = target.graph().parts[t];
    mapped.clear();
    if (is_mirror_pair(tg, target.graph(), k, target_plane, target_extent)) {
      // A member of a left / right pair: folded onto the plane, it lies on a single part there.
      for (Vec3 x : target.original_samples(t)) {
        x[k] = target_plane;
        mapped.push_back(onto_source(x));
      }
      PartId best;
      double best_mean = max_distance;
      for (const PartId s : source.graph().parts.ids()) {
        const Part& part = source.graph().parts[s];
        if (!source.groups()[source.group_of(s)].is_single() || !centred_on(part.bounding_box(), k, source_plane, source_extent))
          continue;
        if (const auto mean = covering_mean(mapped, part, fine[s.index()], best_mean, max_single); mean && *mean <= best_mean) {
          best_mean = *mean;
          best = s;
        }
      }
      if (best.is_valid() && covers_back(source.graph().parts[best], tpart, true)) out.emplace_back(best, t);
    } else if (tg.is_single() && centred_on(tpart.bounding_box(), k, target_plane, target_extent)) {
      // A single part on the plane: it lies on the fold of a source left / right pair.
      for (const Vec3& x : target.original_samples(t)) mapped.push_back(onto_source(x));
      SearchGroupId best;
      double best_mean = max_distance;
      for (const SearchGroupId g : source.groups().ids()) {
        const SearchGroup& sg = source.groups()[g];
        if (!is_mirror_pair(sg, source.graph(), k, source_plane, source_extent)) continue;
        const PartId m = sg.members[0];
        if (!folded_part[m.index()]) {
          Part p = source.graph().parts[m];
          for (Vec3& c : p.controls()) c[k] = source_plane;
          folded_part[m.index()] = std::move(p);
        }
        if (const auto mean = covering_mean(mapped, *folded_part[m.index()], folded[m.index()], best_mean, max_single);
            mean && *mean <= best_mean) {
          best_mean = *mean;
          best = g;
        }
      }
      if (best.is_valid() && covers_back(*folded_part[source.groups()[best].members[0].index()], tpart, false))
        for (const PartId m : source.groups()[best].members) out.emplace_back(m, t);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

// Which parts of a shape are members of a flat left / right pair (as flat_pair_folds), and which
// are narrow single parts on the plane, each with its reach across the plane relative to the
// shape's extent (the pair's whole span for members).
struct PlaneRoles {
  std::vector<double> flat_span;    // > 0: member of a flat pair, the pair's relative span
  std::vector<double> single_span;  // > 0: single part centred on the plane, its relative reach
};

PlaneRoles plane_roles(const ShapeSamples& s, int k) {
  const StructureGraph& g = s.graph();
  const Box3 box = g.bounding_box();
  const double plane = box.center()[k], extent = std::max(box.sizes()[k], 1e-9);
  PlaneRoles roles{std::vector<double>(g.parts.size(), 0.0), std::vector<double>(g.parts.size(), 0.0)};
  for (const SearchGroupId id : s.groups().ids()) {
    const SearchGroup& grp = s.groups()[id];
    if (grp.is_single()) {
      const Box3 b = g.parts[grp.members[0]].bounding_box();
      if (centred_on(b, k, plane, extent)) roles.single_span[grp.members[0].index()] = std::max(b.sizes()[k], 1e-12) / extent;
      continue;
    }
    if (grp.kind != SymmetryKind::Reflection || grp.members.size() != 2 || !centred_on(grp.box, k, plane, extent)) continue;
    const bool flat = std::all_of(grp.members.begin(), grp.members.end(), [&](PartId p) {
      const Vec3 size = g.parts[p].bounding_box().sizes();
      return size[k] > std::max(size[(k + 1) % 3], size[(k + 2) % 3]);
    });
    if (flat)
      for (const PartId p : grp.members) roles.flat_span[p.index()] = grp.box.sizes()[k] / extent;
  }
  return roles;
}

}  // namespace

std::vector<std::pair<PartId, PartId>> flat_pair_folds(const ShapeSamples& source, const ShapeSamples& target,
                                                       std::span<const std::pair<PartId, PartId>> pairs) {
  std::vector<std::pair<PartId, PartId>> out;
  const int k = source.mirror_axis();
  if (k < 0 || k != target.mirror_axis()) return out;
  const PlaneRoles a = plane_roles(source, k), b = plane_roles(target, k);
  const auto folds = [](double flat_span, double single_span) {
    return flat_span > 0.0 && single_span > 0.0 && single_span < 0.5 * flat_span;
  };
  for (const auto& [s, t] : pairs) {
    TOPOMORPH_CHECK(s.index() < a.flat_span.size() && t.index() < b.flat_span.size(),
                    "flat_pair_folds: pair (" + std::to_string(s.index()) + ", " + std::to_string(t.index()) +
                        ") names a part outside the shapes");
    if (folds(a.flat_span[s.index()], b.single_span[t.index()]) || folds(b.flat_span[t.index()], a.single_span[s.index()]))
      out.emplace_back(s, t);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace topomorph
