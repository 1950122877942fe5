// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the GeoTopo self-distortion energy E = f(Ed, Ec, Es) on structural rods (thesis §3.4.3,
// Eqs. 3.1-3.5; the code's global-norm form, ORIGINAL-CODE-FACTS §2.4).
#pragma once

#include <cstdint>
#include <vector>

#include "core/geotopo/deformed_shape.h"
#include "core/geotopo/geotopo_options.h"
#include "core/geotopo/shape_samples.h"

namespace topomorph {

/// The energy and its three penalty terms. Code form: each term and the total in [0, 1].
struct CorrespondenceEnergy {
  double deformation = 0.0;   ///< Ed: rod direction changes (thesis Eq. 3.2-3.3)
  double connectivity = 0.0;  ///< Ec: contacts drifting apart (thesis Eq. 3.4)
  double split = 0.0;         ///< Es: solidity change of split / merged groups (thesis Eq. 3.5)
  double total = 0.0;         ///< the combination of EnergyContext::form
  /// Thesis Eq. 3.1 total of the same state whatever the form: Σ_contacts Ed + w_c Σ_contacts Ec +
  /// w_s Es. It grows with the source's contact count, which is what DirectionRule::SummedEnergy uses.
  double summed = 0.0;
  bool operator==(const CorrespondenceEnergy&) const = default;
};

/// What an evaluation reads besides the state: both prepared shapes and the combination.
/// The shapes are borrowed and must outlive the context.
struct EnergyContext {
  const ShapeSamples* source = nullptr;
  const ShapeSamples* target = nullptr;
  EnergyWeights weights;
  EnergyForm form = EnergyForm::Code;
};

/// Per-thread scratch of the incremental evaluation; owned by the caller and reused across
/// candidates (grows to the largest shape seen, then never allocates).
class EnergyScratch {
 public:
  std::vector<ContactId> dirty;
  std::vector<std::uint8_t> mark;
};

/// Incremental evaluation: recomputes the samples of parts marked moved (basis weights × controls),
/// the rods of the contacts touching them, then sums the cached per-contact terms; clears the moved
/// flags and stores the total in state.energy. No allocation once `scratch` is warm.
/// Rods: for every contact (a, b), every instance pair (a split part is the union of its copies),
/// every sample pair; D = max(0, r̂·r̂′), and a rod of zero original length counts as kept (D = 1)
/// while its current length stays below 1e-6, else D = 0 (the code's NaN → 0 made identity cost > 0).
/// Ed = 1 − √(Σ_c S_c / Σ_c n_a n_b) with S_c = Σ D² / (copies_a copies_b); Ec from the shortest rods
/// (c = 1 if d′ ≤ d, else 1 − min(1, d′/max(1e-6, f)); 0.5 when both ends fit the same target part);
/// Es = 1 − ‖S‖/√n over source groups (ALGORITHM-NOTES "Energy terms").
/// \pre state was built from *context.source; group targets index *context.target's groups.
[[nodiscard]] CorrespondenceEnergy evaluate_energy(const EnergyContext& context, DeformedShape& state, EnergyScratch& scratch);

/// Reference oracle: the same energy recomputed from scratch, splines evaluated from the state's
/// control points and the original rods from the prepared source graph. Allocates; for tests and
/// benchmarks (must agree with evaluate_energy to 1e-9).
[[nodiscard]] CorrespondenceEnergy evaluate_energy_full(const EnergyContext& context, const DeformedShape& state);

/// S of one source group mapped to one target group (ALGORITHM-NOTES "Solidity", §2.4 rules);
/// 1 when `target` is invalid (not yet matched).
[[nodiscard]] double split_similarity(const SearchGroup& source, const SearchGroup* target, const ShapeSamples& source_shape,
                                      const ShapeSamples& target_shape);

}  // namespace topomorph
