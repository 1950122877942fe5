// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: reported matches of matched repeated arrays.
#include "core/geotopo/expand_groups.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace topomorph {
namespace {

// Member centres of a group in the searched frame: unit height, bottom centre at the origin, any
// turn applied. Not stretched to a common box: two members are told apart only where they lie
// where their counterparts lie, not merely in the same place relative to shapes of other sizes.
std::vector<Vec3> member_centres(const SearchGroup& g, const ShapeSamples& shape) {
  std::vector<Vec3> out;
  for (PartId p : g.members) out.push_back(shape.graph().parts[p].centre());
  return out;
}

// Smallest distance between two of the positions (infinity for fewer than two).
double member_spacing(const std::vector<Vec3>& x) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) best = std::min(best, (x[i] - x[j]).norm());
  return best;
}

}  // namespace

bool is_repeated_group(const SearchGroup& g, const ShapeSamples& shape) {
  if (g.kind == SymmetryKind::Translation || (g.kind == SymmetryKind::Rotation && g.members.size() >= 5)) return true;
  if (g.kind != SymmetryKind::Rotation) return false;
  const Vec3 axis = g.generator.axis.normalized();
  return axis.allFinite() && std::all_of(g.members.begin(), g.members.end(), [&](PartId p) {
           const Part& part = shape.graph().parts[p];
           if (!part.is_curve()) return false;
           const Vec3 d = (part.point(1, 0) - part.point(0, 0)).normalized();
           Vec3 radial = part.centre() - g.axis_point;
           radial -= radial.dot(axis) * axis;
           // Within ~45° of the plane across the axis, and of the radial direction in that plane.
           return d.allFinite() && std::abs(d.dot(axis)) < 0.7 && radial.norm() > 1e-9 &&
                  std::abs((d - d.dot(axis) * axis).normalized().dot(radial.normalized())) > 0.7;
         });
}

std::optional<std::vector<std::size_t>> pair_members_by_position(const SearchGroup& source_group, const ShapeSamples& source,
                                                                 const SearchGroup& target_group, const ShapeSamples& target,
                                                                 double tolerance) {
  const std::size_t n = source_group.members.size();
  if (n != target_group.members.size() || n < 2 || !(tolerance > 0.0)) return std::nullopt;
  const std::vector<Vec3> xs = member_centres(source_group, source), xt = member_centres(target_group, target);
  const double reach = std::min(tolerance, 0.49) * std::min(member_spacing(xs), member_spacing(xt));
  std::vector<std::size_t> partner(n);
  std::vector<char> taken(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j)
      if (const double d = (xs[i] - xt[j]).norm(); d < best_d) {
        best_d = d;
        best = j;
      }
    // Within less than half the spacing of one member, a member is nearer to no other one: the
    // nearest partners are then one-to-one (the check on `taken` only guards rounding).
    if (!(best_d <= reach) || taken[best]) return std::nullopt;
    taken[best] = 1;
    partner[i] = best;
  }
  return partner;
}

std::vector<PartMatch> expansion_matches(const ShapeSamples& source, const ShapeSamples& target, const DeformedShape& state,
                                         const Correspondence& c, bool reversed, double position_tolerance) {
  std::vector<PartMatch> out;
  for (SearchGroupId g : source.groups().ids()) {
    const SearchGroupId t = state.group_target(g);
    if (!t.is_valid()) continue;
    const SearchGroup& sg = source.groups()[g];
    const SearchGroup& tg = target.groups()[t];
    if (sg.is_single() || tg.is_single() || !is_repeated_group(sg, source) || !is_repeated_group(tg, target)) continue;
    // Members their positions tell apart pair one-to-one (each with the counterpart it lies on);
    // otherwise every member pairs with every member. Either way the pairs the search did not make
    // are added as expansion matches, so each (source part, target part) pair keeps one origin.
    const std::optional<std::vector<std::size_t>> by_position =
        pair_members_by_position(sg, source, tg, target, position_tolerance);
    for (std::size_t i = 0; i < sg.members.size(); ++i) {
      const PartId member = sg.members[i];
      std::vector<PartId> others = by_position ? std::vector<PartId>{tg.members[(*by_position)[i]]} : tg.members;
      for (const PartMatch& m : c.matches) {
        const auto& mine = reversed ? m.target : m.source;
        if (std::find(mine.begin(), mine.end(), member) == mine.end()) continue;
        for (PartId q : reversed ? m.source : m.target) std::erase(others, q);
      }
      if (others.empty()) continue;
      std::sort(others.begin(), others.end());
      PartMatch m{{member}, others, MatchOrigin::Expansion};
      if (reversed) std::swap(m.source, m.target);
      out.push_back(std::move(m));
    }
  }
  return out;
}

std::vector<std::pair<PartId, PartId>> lone_part_array_pairs(const ShapeSamples& source, const ShapeSamples& target,
                                                             const DeformedShape& state, double reach) {
  std::vector<std::pair<PartId, PartId>> out;
  if (!(reach > 0.0)) return out;
  std::vector<std::pair<PartId, PartId>> fitted;  // (source part, target part) of one group pair
  std::vector<PartId> partners;
  for (SearchGroupId g : source.groups().ids()) {
    const SearchGroupId t = state.group_target(g);
    if (!t.is_valid()) continue;
    const SearchGroup& sg = source.groups()[g];
    const SearchGroup& tg = target.groups()[t];
    // One side a single part, the other a repeated array.
    const bool target_array = sg.is_single() && !tg.is_single() && is_repeated_group(tg, target);
    const bool source_array = tg.is_single() && !sg.is_single() && is_repeated_group(sg, source);
    if (!target_array && !source_array) continue;
    fitted.clear();
    for (PartId p : sg.members)
      for (std::uint32_t i = static_cast<std::uint32_t>(p.index()); i != PartInstance::kNone; i = state.instance(i).next)
        if (const PartId q = state.instance(i).target;
            q.is_valid() && std::find(tg.members.begin(), tg.members.end(), q) != tg.members.end())
          fitted.emplace_back(p, q);
    std::sort(fitted.begin(), fitted.end());
    fitted.erase(std::unique(fitted.begin(), fitted.end()), fitted.end());
    // The single part against the array members it was paired with.
    for (PartId lone : target_array ? sg.members : tg.members) {
      partners.clear();
      for (const auto& [p, q] : fitted)
        if ((target_array ? p : q) == lone) partners.push_back(target_array ? q : p);
      if (partners.size() < 2) continue;
      const Part& part = (target_array ? source : target).graph().parts[lone];
      const StructureGraph& array_graph = (target_array ? target : source).graph();
      PartId nearest = partners.front();
      double best_d = std::numeric_limits<double>::infinity();
      for (PartId m : partners)
        if (const double d = (array_graph.parts[m].centre() - part.centre()).norm(); d < best_d) {
          best_d = d;
          nearest = m;
        }
      const double size =
          std::max(part.bounding_box().diagonal().norm(), array_graph.parts[nearest].bounding_box().diagonal().norm());
      if (best_d <= reach * size) continue;
      for (PartId m : partners) out.push_back(target_array ? std::pair{lone, m} : std::pair{m, lone});
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace topomorph
