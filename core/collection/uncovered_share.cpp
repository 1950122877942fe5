// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: uncovered structure of a part correspondence.
#include "core/collection/uncovered_share.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/common/errors.h"

namespace topomorph {

IdVector<PartId, double> structure_samples(const StructureGraph& graph, double spacing) {
  TOPOMORPH_CHECK(spacing > 0.0, "structure_samples: spacing must be > 0 (got " + std::to_string(spacing) + ")");
  // The normalisation is a similarity: lengths scale by its factor, areas by its square.
  const double scale = normalization_transform(graph).linear().col(0).norm();
  IdVector<PartId, double> out(graph.part_count(), 0.0);
  for (PartId p : graph.parts.ids()) {
    const Part& part = graph.parts[p];
    const double extent = part.extent();
    if (!std::isfinite(extent))
      throw InvalidInput("structure_samples: part " + std::to_string(p.value) + " '" + part.name + "' of '" + graph.name +
                         "' has a non-finite extent");
    const double samples = part.is_curve() ? extent * scale / spacing : extent * scale * scale / (spacing * spacing);
    out[p] = std::max(1.0, samples);
  }
  return out;
}

UncoveredShares uncovered_shares(const IdVector<PartId, double>& source_samples, const IdVector<PartId, double>& target_samples,
                                 std::span<const PartPair> pairs, CoverageRule rule) {
  const std::size_t ns = source_samples.size(), nt = target_samples.size();
  for (const auto& [s, t] : pairs)
    if (!s.is_valid() || s.index() >= ns || !t.is_valid() || t.index() >= nt)
      throw InvalidInput("uncovered_shares: pair (" + std::to_string(s.value) + ", " + std::to_string(t.value) +
                         ") outside shapes of " + std::to_string(ns) + " and " + std::to_string(nt) + " parts");
  // Union-find over source parts 0..ns-1 and target parts ns..ns+nt-1: groups of parts joined by pairs.
  std::vector<std::size_t> parent(ns + nt);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  const auto find = [&parent](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<bool> matched(ns + nt, false);
  for (const auto& [s, t] : pairs) {
    matched[s.index()] = matched[ns + t.index()] = true;
    parent[find(s.index())] = find(ns + t.index());
  }
  std::vector<double> group_source(ns + nt, 0.0), group_target(ns + nt, 0.0);
  double total_source = 0.0, total_target = 0.0;
  for (std::size_t k = 0; k < ns; ++k) {
    total_source += source_samples[PartId(k)];
    if (matched[k]) group_source[find(k)] += source_samples[PartId(k)];
  }
  for (std::size_t k = 0; k < nt; ++k) {
    total_target += target_samples[PartId(k)];
    if (matched[ns + k]) group_target[find(ns + k)] += target_samples[PartId(k)];
  }
  double covered_source = 0.0, covered_target = 0.0;
  for (std::size_t g = 0; g < ns + nt; ++g) {
    if (rule == CoverageRule::Balanced) {
      const double both = std::min(group_source[g], group_target[g]);
      covered_source += both;
      covered_target += both;
    } else {
      covered_source += group_source[g];
      covered_target += group_target[g];
    }
  }
  const auto share = [](double covered, double total) { return total > 0.0 ? std::clamp(1.0 - covered / total, 0.0, 1.0) : 0.0; };
  return {share(covered_source, total_source), share(covered_target, total_target)};
}

}  // namespace topomorph
