// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: collection-distance inputs from a result store.
#include "engine/cli/store_distances.h"

#include <limits>

#include "storage/store_labels.h"

namespace topomorph::engine {

StoreDistances::StoreDistances(const storage::AllPairsManifest& manifest, CoverageRule rule) : rule_(rule) {
  for (const StructureGraph& g : storage::store_graphs(manifest)) samples_.push_back(structure_samples(g));
}

PairDistanceInputs StoreDistances::inputs(const storage::PairRecord& r) const {
  if (!r.ok) return {};
  const std::vector<PartPair> pairs = storage::correspondence_pairs(r);
  const UncoveredShares u = uncovered_shares(samples_.at(r.source), samples_.at(r.target), pairs, rule_);
  return {r.energy, r.energy_forward, r.energy_backward, u.source, u.target};
}

std::vector<double> StoreDistances::row(const storage::StoreReader& reader, std::uint32_t i,
                                        const CollectionDistanceOptions& options) const {
  const std::uint32_t n = reader.shape_count();
  std::vector<double> out(n, std::numeric_limits<double>::quiet_NaN());
  out.at(i) = 0.0;
  for (std::uint32_t j = 0; j < i; ++j)
    if (const auto r = reader.pair(j, i); r && r->ok) out[j] = collection_distance(inputs(*r), options);
  for (const storage::PairRecord& r : reader.row_pairs(i))
    if (r.ok) out[r.target] = collection_distance(inputs(r), options);
  return out;
}

const char* to_string(CoverageRule rule) { return rule == CoverageRule::Balanced ? "balanced" : "parts"; }

}  // namespace topomorph::engine
