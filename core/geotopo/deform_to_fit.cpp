// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: deform-to-fit of one assigned pair of groups.
#include "core/geotopo/deform_to_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "core/geotopo/fit_geometry.h"

namespace topomorph {
using namespace detail;  // the fitting vocabulary of this file (a .cpp, never a header)

std::vector<std::vector<PartId>> resolve_part_targets(const SearchGroup& s, const SearchGroup& t) {
  const std::size_t n = s.members.size(), m = t.members.size();
  std::vector<std::vector<PartId>> out(n);
  if (m == 1) {
    for (auto& o : out) o = {t.members[0]};
    return out;
  }
  if (n == 1) {
    out[0] = t.members;
    return out;
  }
  struct Pair {
    double d;
    std::size_t i, j;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < m; ++j) pairs.push_back({(s.member_position[i] - t.member_position[j]).squaredNorm(), i, j});
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<char> used_s(n, 0), used_t(m, 0);
  for (const Pair& p : pairs) {
    if (used_s[p.i] || used_t[p.j]) continue;
    used_s[p.i] = used_t[p.j] = 1;
    out[p.i].push_back(t.members[p.j]);
  }
  // Leftovers join their nearest partner (pairs are sorted, so the first hit is the nearest).
  for (std::size_t j = 0; j < m; ++j)
    if (!used_t[j])
      for (const Pair& p : pairs)
        if (p.j == j) {
          out[p.i].push_back(t.members[j]);
          break;
        }
  for (std::size_t i = 0; i < n; ++i)
    if (out[i].empty())
      for (const Pair& p : pairs)
        if (p.i == i) {
          out[i].push_back(t.members[p.j]);
          break;
        }
  for (auto& o : out) std::sort(o.begin(), o.end());
  return out;
}

bool can_cut(const ShapeSamples& source, const ShapeSamples& target, SearchGroupId sg, SearchGroupId tg, std::size_t max_pieces) {
  const SearchGroup& s = source.groups()[sg];
  const SearchGroup& t = target.groups()[tg];
  if (!s.is_single() || t.members.size() < 2 || t.members.size() > max_pieces) return false;
  if (!source.graph().parts[s.members[0]].is_curve()) return false;
  return std::all_of(t.members.begin(), t.members.end(), [&](PartId p) { return target.graph().parts[p].is_curve(); });
}

void deform_to_fit(const ShapeSamples& source, const ShapeSamples& target, const GroupAssignment& a,
                   const std::vector<std::vector<PartId>>& part_targets, DeformedShape& state) {
  const SearchGroup& sg = source.groups()[a.source];
  const StructureGraph& sgraph = source.graph();
  const StructureGraph& tgraph = target.graph();
  std::vector<Vec3> poly;

  // Curves merged onto one target sheet become strips across it (the code's sheet → curves merge).
  std::vector<std::vector<std::size_t>> onto(tgraph.parts.size());
  for (std::size_t i = 0; i < sg.members.size(); ++i)
    if (part_targets[i].size() == 1 && sgraph.parts[sg.members[i]].is_curve()) onto[part_targets[i][0].index()].push_back(i);

  for (std::size_t i = 0; i < sg.members.size(); ++i) {
    const PartId p = sg.members[i];
    const Part& part = sgraph.parts[p];
    const std::size_t nc = source.control_count(p);
    const auto& targets = part_targets[i];
    const auto primary = static_cast<std::uint32_t>(p.index());
    if (targets.size() == 1) {
      const PartId t = targets[0];
      const Part& tp = tgraph.parts[t];
      const auto& mates = onto[t.index()];
      if (!tp.is_curve() && mates.size() > 1) {
        // Strip of this curve, ordered across the sheet. A translational array (bars, slats) runs
        // side by side, so its strips are the iso-lines running the way the curves do (the code's
        // convertToNURBSCurve "along the curve direction": bars merged onto a headboard panel stay
        // upright); other merges take the longer side's iso-lines, as one curve does.
        const BSplineSheet& sh = tp.sheet();
        const auto [lu, lv] = grid_lengths(sh.controls(), sh.count_u(), sh.count_v());
        bool along_u = lu >= lv;
        if (sg.kind == SymmetryKind::Translation) {
          const Vec3 du = sh.point(1, 0.5) - sh.point(0, 0.5), dv = sh.point(0.5, 1) - sh.point(0.5, 0);
          double with_u = 0.0, with_v = 0.0;
          for (std::size_t k : mates) {
            const auto c = std::as_const(state).controls(static_cast<std::uint32_t>(sg.members[k].index()),
                                                         source.control_count(sg.members[k]));
            const Vec3 d = c.back() - c.front();
            with_u += std::abs(d.dot(du)) / std::max(du.norm(), 1e-12);
            with_v += std::abs(d.dot(dv)) / std::max(dv.norm(), 1e-12);
          }
          if (with_u != with_v) along_u = with_u > with_v;
        }
        const Vec3 across = along_u ? Vec3(sh.point(0.5, 1) - sh.point(0.5, 0)) : Vec3(sh.point(1, 0.5) - sh.point(0, 0.5));
        std::vector<std::pair<double, std::size_t>> order;
        for (std::size_t k : mates) {
          const auto c = std::as_const(state).controls(static_cast<std::uint32_t>(sg.members[k].index()),
                                                       source.control_count(sg.members[k]));
          order.emplace_back(polyline_centre(c).dot(across), k);
        }
        std::stable_sort(order.begin(), order.end());
        const auto rank = static_cast<std::size_t>(
            std::find_if(order.begin(), order.end(), [&](const auto& o) { return o.second == i; }) - order.begin());
        const double at = (static_cast<double>(rank) + 0.5) / static_cast<double>(mates.size());
        iso_line(tp, at, std::max<std::size_t>(16, nc), poly, true, along_u);
        fit_curve(state.controls(primary, nc), poly);
      } else {
        fit_instance(part, state.controls(primary, nc), tp, poly);
      }
      state.instance(primary).target = t;
    } else {
      // One → many. Targets ordered nearest-first (clones) or along the curve (equal-length cuts).
      std::vector<PartId> order = targets;
      const auto cur = std::as_const(state).controls(primary, nc);
      const Vec3 centre = polyline_centre(cur);
      const bool cut = a.split == SplitMode::EqualLengthCut && part.is_curve() &&
                       targets.size() <= source.options().max_cut_pieces &&
                       std::all_of(targets.begin(), targets.end(), [&](PartId t) { return tgraph.parts[t].is_curve(); });
      const Vec3 dir = cur.back() - cur.front();
      std::vector<std::pair<double, std::size_t>> keyed;
      for (std::size_t k = 0; k < order.size(); ++k) {
        const Vec3 tc = polyline_centre(tgraph.parts[order[k]].controls());
        keyed.emplace_back(cut ? tc.dot(dir) : (tc - centre).squaredNorm(), k);
      }
      std::stable_sort(keyed.begin(), keyed.end());
      std::vector<PartId> sorted;
      for (const auto& kv : keyed) sorted.push_back(order[kv.second]);
      std::vector<std::uint32_t> inst{primary};
      for (std::size_t k = 1; k < sorted.size(); ++k) inst.push_back(state.add_instance(source, p));
      for (std::size_t k = 0; k < sorted.size(); ++k) {
        PartInstance& pi = state.instance(inst[k]);
        pi.target = sorted[k];
        pi.piece = cut ? static_cast<std::uint16_t>(k) : 0;
        pi.piece_count = cut ? static_cast<std::uint16_t>(sorted.size()) : 1;
        auto controls = state.controls(inst[k], nc);
        const Part& tp = tgraph.parts[sorted[k]];
        if (cut) {
          // Orient every piece along the source curve's direction.
          const auto& tcs = tp.curve().controls();
          const bool rev = (tcs.back() - tcs.front()).dot(dir) < 0;
          resample_grid(tcs, tcs.size(), 1, controls, nc, 1, rev, false);
        } else {
          fit_instance(part, controls, tp, poly);
        }
      }
    }
    state.set_fixed(p);
    state.mark_moved(p);
  }
  state.set_group_target(a.source, a.target);
}

}  // namespace topomorph
