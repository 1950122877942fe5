// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the directed GeoTopo beam search.
#include "core/geotopo/beam_search.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/geotopo/propagate_proximity.h"

namespace topomorph {
namespace {

struct Child {
  double energy = 0.0;
  std::uint32_t parent = 0;
  SearchGroupId target;
  SplitMode split = SplitMode::Clone;
  bool passes = true;
  bool evaluated = true;
};

bool child_less(const Child& a, const Child& b) {
  return std::tie(a.energy, a.parent, a.target, a.split) < std::tie(b.energy, b.parent, b.target, b.split);
}

// SplitOptions::sheet_splits_onto_arrays_only: one sheet may split onto several curves only when
// they are a translational array, side by side, which the code's pseudo-split reads as a sheet cut
// into strips. Two legs at opposite corners or a fan are no strips of one sheet; splitting a forced
// footboard panel onto a bed's two legs was the commonest wrong match of the benchmark.
bool is_plausible_split(const ShapeSamples& source, const ShapeSamples& target, SearchGroupId g, SearchGroupId t) {
  const SearchGroup& sg = source.groups()[g];
  const SearchGroup& tg = target.groups()[t];
  if (!sg.is_single() || source.graph().parts[sg.members[0]].is_curve() || tg.is_single() || tg.kind == SymmetryKind::Translation)
    return true;
  return !std::all_of(tg.members.begin(), tg.members.end(), [&](PartId q) { return target.graph().parts[q].is_curve(); });
}

// Mean member size of each group (control-box diagonal over the shape's box diagonal) when every
// member is a curve, else −1 (SearchGroup::box spans the whole group, not one member). Relative to
// the whole box, not the unit height: a bed with a tall headboard has short rails at unit height.
std::vector<double> curve_member_sizes(const ShapeSamples& shape) {
  std::vector<double> out;
  out.reserve(shape.groups().size());
  Box3 whole;
  for (const Part& part : shape.graph().parts)
    for (const Vec3& c : part.controls()) whole.extend(c);
  const double scale = std::max(whole.diagonal().norm(), 1e-9);
  for (SearchGroupId g : shape.groups().ids()) {
    double sum = 0.0;
    bool curves = true;
    for (PartId p : shape.groups()[g].members) {
      const Part& part = shape.graph().parts[p];
      curves = curves && part.is_curve();
      sum += bounding_box(part.controls()).diagonal().norm();
    }
    out.push_back(curves ? sum / (scale * static_cast<double>(shape.groups()[g].members.size())) : -1.0);
  }
  return out;
}

// The driver of one directed search; all buffers live here and are reused level after level.
class BeamSearch {
 public:
  BeamSearch(const ShapeSamples& source, const ShapeSamples& target, const GeoTopoOptions& options)
      : source_(source),
        target_(target),
        options_(options),
        resolved_(source.groups().size() * target.groups().size()),
        has_resolved_(resolved_.size(), 0),
        source_sizes_(curve_member_sizes(source)),
        target_sizes_(curve_member_sizes(target)) {
    context_.source = &source;
    context_.target = &target;
    context_.weights = options.weights;
    context_.form = options.energy_form;
  }

  DirectedSearchResult run(const std::vector<SearchGroupId>& only) {
    DirectedSearchResult out;
    std::vector<SearchGroupId> order;
    for (SearchGroupId g : source_.search_order())
      if (only.empty() || std::find(only.begin(), only.end(), g) != only.end()) order.push_back(g);
    const std::size_t n_targets = target_.groups().size();
    const std::size_t global_width = std::max<std::size_t>({options_.search.global_width, n_targets, 1});
    const std::size_t local_width = std::max<std::size_t>(options_.search.local_width, 1);

    std::vector<DeformedShape> beams(1, DeformedShape(source_));
    evaluate(beams[0], out.run);
    std::vector<DeformedShape> next;
    DeformedShape trial;
    std::vector<Child> all, local, kept;
    std::vector<SearchGroupId> candidates;
    for (SearchGroupId g : order) {
      all.clear();
      kept.clear();
      bool any_passes = false;
      // Candidate target groups of g: the plausible ones, or all when none is (every source group
      // is matched).
      candidates.clear();
      for (SearchGroupId t : target_.groups().ids())
        if (!options_.splits.sheet_splits_onto_arrays_only || is_plausible_split(source_, target_, g, t)) candidates.push_back(t);
      if (candidates.empty()) candidates = target_.groups().ids();
      // Expand every beam against every candidate target group (and every split variant).
      for (std::uint32_t b = 0; b < beams.size(); ++b) {
        for (SearchGroupId t : candidates) {
          const bool centre_ok = !options_.search.use_gates ||
                                 (source_.groups()[g].normalized_centre - target_.groups()[t].normalized_centre).norm() <
                                     options_.search.centre_gate;
          const bool size_ok = !options_.search.use_gates || size_passes(g, t);
          for (int variant = 0; variant < 2; ++variant) {
            const SplitMode split = variant == 0 ? SplitMode::Clone : SplitMode::EqualLengthCut;
            if (split == SplitMode::EqualLengthCut &&
                (!options_.splits.allow_equal_length_cuts || !can_cut(source_, target_, g, t, options_.splits.max_cut_pieces)))
              continue;
            Child c{0.0, b, t, split, centre_ok && size_ok, false};
            if (!centre_ok) {
              ++out.run.gated_centre;
            } else if (!size_ok) {
              ++out.run.gated_size;
            } else {
              c.energy = expand(beams[b], {g, t, split}, trial, out.run);
              c.evaluated = true;
              if (options_.search.use_gates && !(c.energy - beams[b].energy < options_.search.increment_gate)) {
                c.passes = false;
                ++out.run.gated_increment;
              }
            }
            any_passes = any_passes || c.passes;
            all.push_back(c);
          }
        }
      }
      if (!any_passes) {
        // Every candidate failed a gate: rank them all ungated (never a stale partial answer).
        ++out.run.fallback_levels;
        for (Child& c : all) {
          if (!c.evaluated) {
            c.energy = expand(beams[c.parent], {g, c.target, c.split}, trial, out.run);
            c.evaluated = true;
          }
          c.passes = true;
        }
      }
      // Local pruning: the k best children of each beam; then global pruning: the K best overall.
      for (std::uint32_t b = 0; b < beams.size(); ++b) {
        local.clear();
        for (const Child& c : all)
          if (c.parent == b && c.passes) local.push_back(c);
        std::sort(local.begin(), local.end(), child_less);
        if (local.size() > local_width) local.resize(local_width);
        kept.insert(kept.end(), local.begin(), local.end());
      }
      std::sort(kept.begin(), kept.end(), child_less);
      if (kept.size() > global_width) kept.resize(global_width);
      next.resize(kept.size());
      for (std::size_t i = 0; i < kept.size(); ++i) {
        next[i] = beams[kept[i].parent];
        apply(next[i], {g, kept[i].target, kept[i].split});
        evaluate(next[i], out.run);
      }
      std::swap(beams, next);
      ++out.run.levels;
    }
    std::size_t best = 0;
    for (std::size_t i = 1; i < beams.size(); ++i)
      if (beams[i].energy < beams[best].energy) best = i;
    out.state = std::move(beams[best]);
    out.run.terms = evaluate_energy_full(context_, out.state);
    out.run.energy = out.run.terms.total;
    return out;
  }

  void apply(DeformedShape& state, const GroupAssignment& a) {
    deform_to_fit(source_, target_, a, resolved(a.source, a.target), state);
    propagate_proximity(source_, state, propagation_, options_.use_symmetry);
  }

 private:
  // BeamSearchOptions::size_gate: curves onto curves of a similar size only.
  bool size_passes(SearchGroupId g, SearchGroupId t) const {
    const double gate = options_.search.size_gate;
    const double a = source_sizes_[g.index()], b = target_sizes_[t.index()];
    if (gate <= 0.0 || a < 0.0 || b < 0.0) return true;
    return std::min(a, b) >= gate * std::max(a, b);
  }

  const std::vector<std::vector<PartId>>& resolved(SearchGroupId s, SearchGroupId t) {
    const std::size_t k = s.index() * target_.groups().size() + t.index();
    if (!has_resolved_[k]) {
      resolved_[k] = resolve_part_targets(source_.groups()[s], target_.groups()[t]);
      has_resolved_[k] = 1;
    }
    return resolved_[k];
  }

  double expand(const DeformedShape& parent, const GroupAssignment& a, DeformedShape& trial, SearchRun& run) {
    trial = parent;  // reuses trial's buffers: no allocation once warm
    apply(trial, a);
    return evaluate(trial, run);
  }

  double evaluate(DeformedShape& state, SearchRun& run) {
    ++run.energy_evaluations;
    if (options_.incremental_energy) return evaluate_energy(context_, state, scratch_).total;
    state.energy = evaluate_energy_full(context_, state).total;
    state.clear_moved();
    return state.energy;
  }

  const ShapeSamples& source_;
  const ShapeSamples& target_;
  const GeoTopoOptions& options_;
  EnergyContext context_;
  EnergyScratch scratch_;
  PropagationScratch propagation_;
  std::vector<std::vector<std::vector<PartId>>> resolved_;
  std::vector<std::uint8_t> has_resolved_;
  std::vector<double> source_sizes_, target_sizes_;
};

}  // namespace

DirectedSearchResult search_beam(const ShapeSamples& source, const ShapeSamples& target, const GeoTopoOptions& options,
                                 const std::vector<SearchGroupId>& only_groups) {
  BeamSearch search(source, target, options);
  return search.run(only_groups);
}

void apply_assignment(const ShapeSamples& source, const ShapeSamples& target, const GroupAssignment& a, DeformedShape& state,
                      bool use_symmetry) {
  deform_to_fit(source, target, a, resolve_part_targets(source.groups()[a.source], target.groups()[a.target]), state);
  PropagationScratch scratch;
  propagate_proximity(source, state, scratch, use_symmetry);
}

}  // namespace topomorph
