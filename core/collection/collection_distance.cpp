// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: collection distances.
#include "core/collection/collection_distance.h"

#include <cmath>
#include <string>

#include "core/common/errors.h"

namespace topomorph {

double collection_distance(const PairDistanceInputs& inputs, const CollectionDistanceOptions& options) {
  TOPOMORPH_CHECK(
      std::isfinite(options.uncovered_weight) && options.uncovered_weight >= 0.0,
      "collection_distance: uncovered_weight must be finite and ≥ 0 (got " + std::to_string(options.uncovered_weight) + ")");
  const double mean_energy = 0.5 * (inputs.energy_forward + inputs.energy_backward);
  switch (options.kind) {
    case CollectionDistance::Energy:
      return inputs.energy;
    case CollectionDistance::MeanEnergy:
      return mean_energy;
    case CollectionDistance::Covered:
      return mean_energy + options.uncovered_weight * 0.5 * (inputs.uncovered_source + inputs.uncovered_target);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

const char* to_string(CollectionDistance kind) {
  switch (kind) {
    case CollectionDistance::Energy:
      return "energy";
    case CollectionDistance::MeanEnergy:
      return "mean-energy";
    case CollectionDistance::Covered:
      return "covered";
  }
  return "unknown";
}

std::optional<CollectionDistance> parse_collection_distance(std::string_view name) {
  for (CollectionDistance k : {CollectionDistance::Energy, CollectionDistance::MeanEnergy, CollectionDistance::Covered})
    if (name == to_string(k)) return k;
  return std::nullopt;
}

}  // namespace topomorph
