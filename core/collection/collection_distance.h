// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: collection distances — the correspondence distance of a shape pair as the collection
// analyses use it (issue 12 "a distance that ranks shapes well"; thesis §3.6.1 "correspondence
// distance").
#pragma once

#include <limits>
#include <optional>
#include <string_view>

namespace topomorph {

/// What a store keeps of one unordered pair (a, b) for its collection distance.
struct PairDistanceInputs {
  double energy = std::numeric_limits<double>::quiet_NaN();           ///< GeoTopoResult::energy: the winning search's energy
  double energy_forward = std::numeric_limits<double>::quiet_NaN();   ///< the a → b search's energy
  double energy_backward = std::numeric_limits<double>::quiet_NaN();  ///< the b → a search's energy
  double uncovered_source =
      std::numeric_limits<double>::quiet_NaN();  ///< uncovered_shares(...).source of the returned correspondence
  double uncovered_target = std::numeric_limits<double>::quiet_NaN();  ///< uncovered_shares(...).target
};

/// Which collection distance.
enum class CollectionDistance {
  /// The thesis' correspondence distance: the returned correspondence's energy (§3.6.1). Favours
  /// a simple shape next to a complex one: the search from the simple one leaves the extra parts
  /// unmatched for free (table_000's nearest shape is a chair on the default benchmark).
  Energy,
  /// ½ (E_a→b + E_b→a): each directed search charges its own source's parts for being forced onto
  /// the target, so the mean charges both shapes' extra structure.
  MeanEnergy,
  /// ½ (E_a→b + E_b→a) + λ · ½ (u_a + u_b), u the uncovered shares of the returned correspondence
  /// (Balanced rule): also charges structure that has no counterpart of similar size (a chair seat
  /// on a bed base). Default: the best-ranking distance measured (README "Collection distance").
  Covered,
};

struct CollectionDistanceOptions {
  CollectionDistance kind = CollectionDistance::Covered;
  /// λ of CollectionDistance::Covered. 0.5 is the middle of the range [0.1, 1.0] that ranks the
  /// default benchmark (seed 2026) perfectly by nearest neighbour (P@5 0.989-0.992 across it); λ was
  /// chosen on seed 2026 alone and held out on seeds 2, 3 and 4 (README "Collection distance").
  double uncovered_weight = 0.5;
};

/// The collection distance of one pair. NaN inputs that the kind reads give NaN (a missing pair).
/// \throw InvalidInput when uncovered_weight is negative or not finite
[[nodiscard]] double collection_distance(const PairDistanceInputs& inputs, const CollectionDistanceOptions& options = {});

/// "energy", "mean-energy", "covered".
[[nodiscard]] const char* to_string(CollectionDistance kind);
/// The kind to_string() spells `name`; nullopt otherwise.
[[nodiscard]] std::optional<CollectionDistance> parse_collection_distance(std::string_view name);

}  // namespace topomorph
