// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the GeoTopo self-distortion energy.
#include "core/geotopo/energy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace topomorph {
namespace {

// Below this length (unit-height units) a rod has no direction (coincident samples).
constexpr double kZeroRod = 1e-6;
constexpr double kZeroRod2 = kZeroRod * kZeroRod;

// Σ D² and the shortest squared length over the rods between two sample sets; `units` are the
// original unit rods, or null when the originals must be normalised on the fly (cut pieces).
struct RodSums {
  double sum_d2 = 0.0;
  double min_l2 = std::numeric_limits<double>::infinity();
};

void add_rods(std::span<const Vec3> a, std::span<const Vec3> b, const Vec3* units, std::span<const Vec3> orig_a,
              std::span<const Vec3> orig_b, RodSums& out) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec3 ai = a[i];
    for (std::size_t j = 0; j < b.size(); ++j, ++k) {
      const Vec3 r = ai - b[j];
      const double l2 = r.squaredNorm();
      out.min_l2 = std::min(out.min_l2, l2);
      Vec3 u;
      if (units != nullptr) {
        u = units[k];
      } else {
        const Vec3 o = orig_a[i] - orig_b[j];
        const double on = o.norm();
        u = on > 1e-12 ? Vec3(o / on) : Vec3(Vec3::Zero());
      }
      if (u.x() == 0.0 && u.y() == 0.0 && u.z() == 0.0) {
        if (l2 <= kZeroRod2) out.sum_d2 += 1.0;
        continue;
      }
      if (l2 <= 1e-300) continue;  // current rod collapsed: no direction, D = 0 (the code's NaN → 0)
      const double dot = u.dot(r);
      if (dot > 0.0) out.sum_d2 += dot * dot / l2;  // D² = (û·r′)² / |r′|², no square root per rod
    }
  }
}

double connectivity_similarity(const ContactRods& r, double current_shortest, bool same_target) {
  if (same_target) return 0.5;
  if (current_shortest <= r.shortest + 1e-12) return 1.0;
  return 1.0 - std::min(1.0, current_shortest / std::max(1e-6, r.longest));
}

bool same_target(const DeformedShape& state, const ContactRods& r) {
  const PartId ta = state.instance(static_cast<std::uint32_t>(r.a.index())).target;
  const PartId tb = state.instance(static_cast<std::uint32_t>(r.b.index())).target;
  return ta.is_valid() && ta == tb;
}

CorrespondenceEnergy combine(const EnergyContext& ctx, const DeformedShape& state,
                             const IdVector<ContactId, double>& rod_similarity, const IdVector<ContactId, double>& shortest) {
  const ShapeSamples& src = *ctx.source;
  const ShapeSamples& tgt = *ctx.target;
  CorrespondenceEnergy e;
  double sum_s = 0.0, sum_n = 0.0, sum_c2 = 0.0;
  double ed_edges = 0.0, ec_edges = 0.0;
  for (ContactId c : src.contacts().ids()) {
    const ContactRods& r = src.contacts()[c];
    const double n = static_cast<double>(r.n_a) * static_cast<double>(r.n_b);
    const double s = std::clamp(rod_similarity[c], 0.0, n);
    sum_s += s;
    sum_n += n;
    const double cc = connectivity_similarity(r, shortest[c], same_target(state, r));
    sum_c2 += cc * cc;
    ed_edges += 1.0 - std::sqrt(s / n);
    ec_edges += 1.0 - cc;
  }
  const std::size_t n_contacts = src.contacts().size();
  double sum_g2 = 0.0;
  for (SearchGroupId g : src.groups().ids()) {
    const SearchGroupId t = state.group_target(g);
    const double s = split_similarity(src.groups()[g], t.is_valid() ? &tgt.groups()[t] : nullptr, src, tgt);
    sum_g2 += s * s;
  }
  const double n_groups = static_cast<double>(src.groups().size());
  e.split = n_groups > 0 ? std::max(0.0, 1.0 - std::sqrt(sum_g2 / n_groups)) : 0.0;
  if (ctx.form == EnergyForm::Code) {
    e.deformation = n_contacts > 0 ? std::max(0.0, 1.0 - std::sqrt(sum_s / sum_n)) : 0.0;
    e.connectivity = n_contacts > 0 ? std::max(0.0, 1.0 - std::sqrt(sum_c2 / static_cast<double>(n_contacts))) : 0.0;
    const double w = ctx.weights.deformation + ctx.weights.connectivity + ctx.weights.split;
    e.total = w > 0 ? (ctx.weights.deformation * e.deformation + ctx.weights.connectivity * e.connectivity +
                       ctx.weights.split * e.split) /
                          w
                    : 0.0;
  } else {
    e.deformation = std::max(0.0, ed_edges);
    e.connectivity = std::max(0.0, ec_edges);
  }
  e.summed = std::max(0.0, ed_edges) + ctx.weights.connectivity * std::max(0.0, ec_edges) + ctx.weights.split * e.split;
  if (ctx.form == EnergyForm::Thesis) e.total = e.summed;
  return e;
}

}  // namespace

double split_similarity(const SearchGroup& source, const SearchGroup* target, const ShapeSamples& source_shape,
                        const ShapeSamples& target_shape) {
  if (target == nullptr) return 1.0;
  if (source.members.size() == 2 && target->members.size() == 2) return 1.0;
  const double a = source.solidity, b = target->solidity;
  double s = 1.0;
  const double hi = std::max(a, b);
  if (hi > 1e-12) s = std::min(a, b) / hi;
  if (source.is_loop != target->is_loop) s = 0.2;
  if (source.is_single() && target->is_single() && !source_shape.graph().parts[source.members[0]].is_curve() &&
      target_shape.graph().parts[target->members[0]].is_curve())
    s *= 0.8;
  return std::isfinite(s) ? std::clamp(s, 0.0, 1.0) : 0.0;
}

CorrespondenceEnergy evaluate_energy(const EnergyContext& ctx, DeformedShape& state, EnergyScratch& scratch) {
  const ShapeSamples& src = *ctx.source;
  const std::size_t n_contacts = src.contacts().size();
  if (scratch.mark.size() < n_contacts) scratch.mark.resize(n_contacts, 0);
  if (scratch.dirty.capacity() < n_contacts) scratch.dirty.reserve(n_contacts);
  scratch.dirty.clear();

  // 1. Samples of moved parts: samples = basis weights × controls (thesis §3.4.3 sampling).
  for (PartId p : src.graph().parts.ids()) {
    if (!state.is_moved(p)) continue;
    const auto basis = src.sample_basis(p);
    const std::size_t nc = src.control_count(p), cv = src.count_v(p);
    for (std::uint32_t i = static_cast<std::uint32_t>(p.index()); i != PartInstance::kNone; i = state.instance(i).next) {
      const auto controls = std::as_const(state).controls(i, nc);
      auto samples = state.samples(i, basis.size());
      for (std::size_t s = 0; s < basis.size(); ++s) samples[s] = apply_basis(basis[s], controls, cv);
    }
    for (ContactId c : src.contacts_of(p))
      if (!scratch.mark[c.index()]) {
        scratch.mark[c.index()] = 1;
        scratch.dirty.push_back(c);
      }
  }
  // 2. Rods of the contacts touching a moved part.
  for (ContactId c : scratch.dirty) {
    scratch.mark[c.index()] = 0;
    const ContactRods& r = src.contacts()[c];
    RodSums sums;
    std::uint32_t pairs = 0;
    for (std::uint32_t ia = static_cast<std::uint32_t>(r.a.index()); ia != PartInstance::kNone; ia = state.instance(ia).next) {
      const PartInstance& A = state.instance(ia);
      const auto sa = std::as_const(state).samples(ia, r.n_a);
      const auto oa = src.piece_samples(r.a, A.piece, A.piece_count);
      for (std::uint32_t ib = static_cast<std::uint32_t>(r.b.index()); ib != PartInstance::kNone; ib = state.instance(ib).next) {
        const PartInstance& B = state.instance(ib);
        const auto sb = std::as_const(state).samples(ib, r.n_b);
        const bool whole = A.piece_count == 1 && B.piece_count == 1;
        add_rods(sa, sb, whole ? &src.rod_unit(r.unit_offset) : nullptr, oa, src.piece_samples(r.b, B.piece, B.piece_count),
                 sums);
        ++pairs;
      }
    }
    state.rod_similarity[c] = sums.sum_d2 / static_cast<double>(pairs);
    state.shortest[c] = std::sqrt(sums.min_l2);
  }
  state.clear_moved();
  const CorrespondenceEnergy e = combine(ctx, state, state.rod_similarity, state.shortest);
  state.energy = e.total;
  return e;
}

CorrespondenceEnergy evaluate_energy_full(const EnergyContext& ctx, const DeformedShape& state) {
  const ShapeSamples& src = *ctx.source;
  const StructureGraph& g = src.graph();
  const std::size_t e = src.samples_per_direction();
  const double step = 1.0 / static_cast<double>(e - 1);
  // Samples of an instance evaluated on a spline rebuilt from its control points.
  auto current_samples = [&](std::uint32_t i) {
    const PartInstance& inst = state.instance(i);
    const Part& part = g.parts[inst.part];
    const auto c = state.controls(i, part.control_count());
    std::vector<Vec3> controls(c.begin(), c.end());
    std::vector<Vec3> out;
    if (part.is_curve()) {
      const BSplineCurve curve(std::move(controls));
      for (std::size_t s = 0; s < e; ++s) out.push_back(curve.point(static_cast<double>(s) * step));
    } else {
      const BSplineSheet sheet(part.sheet().count_u(), part.sheet().count_v(), std::move(controls));
      for (std::size_t s = 0; s < e; ++s)
        for (std::size_t t = 0; t < e; ++t)
          out.push_back(sheet.point(static_cast<double>(s) * step, static_cast<double>(t) * step));
    }
    return out;
  };
  auto original_samples = [&](std::uint32_t i) {
    const PartInstance& inst = state.instance(i);
    const Part& part = g.parts[inst.part];
    std::vector<Vec3> out;
    const double m = inst.piece_count;
    if (part.is_curve()) {
      for (std::size_t s = 0; s < e; ++s) out.push_back(part.point((inst.piece + static_cast<double>(s) * step) / m, 0.0));
    } else {
      for (std::size_t s = 0; s < e; ++s)
        for (std::size_t t = 0; t < e; ++t)
          out.push_back(part.point(static_cast<double>(s) * step, static_cast<double>(t) * step));
    }
    return out;
  };
  IdVector<ContactId, double> rod_similarity(src.contacts().size(), 0.0), shortest(src.contacts().size(), 0.0);
  for (ContactId c : src.contacts().ids()) {
    const ContactRods& r = src.contacts()[c];
    double sum = 0.0, min_len = std::numeric_limits<double>::infinity();
    double pairs = 0.0;
    for (std::uint32_t ia = static_cast<std::uint32_t>(r.a.index()); ia != PartInstance::kNone; ia = state.instance(ia).next) {
      const auto ca = current_samples(ia), oa = original_samples(ia);
      for (std::uint32_t ib = static_cast<std::uint32_t>(r.b.index()); ib != PartInstance::kNone; ib = state.instance(ib).next) {
        const auto cb = current_samples(ib), ob = original_samples(ib);
        for (std::size_t i = 0; i < ca.size(); ++i)
          for (std::size_t j = 0; j < cb.size(); ++j) {
            const Vec3 before = oa[i] - ob[j], after = ca[i] - cb[j];
            const double lb = before.norm(), la = after.norm();
            min_len = std::min(min_len, la);
            double d = 0.0;
            if (lb <= 1e-12) {
              d = la <= kZeroRod ? 1.0 : 0.0;
            } else if (la * la > 1e-300) {
              d = std::max(0.0, before.dot(after) / (lb * la));
            }
            sum += d * d;
          }
        pairs += 1.0;
      }
    }
    rod_similarity[c] = sum / pairs;
    shortest[c] = min_len;
  }
  return combine(ctx, state, rod_similarity, shortest);
}

}  // namespace topomorph
