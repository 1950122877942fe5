// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the directed GeoTopo beam search (thesis §3.5 "Beam search", Fig. 3.6-3.7).
#pragma once

#include <cstddef>

#include "core/geotopo/deform_to_fit.h"
#include "core/geotopo/deformed_shape.h"
#include "core/geotopo/energy.h"
#include "core/geotopo/geotopo_options.h"
#include "core/geotopo/shape_samples.h"

namespace topomorph {

/// What one directed search did.
struct SearchRun {
  bool reversed = false;      ///< searched target → source
  bool turned = false;        ///< the searched target was turned 180° about +z
  bool quarter_turn = false;  ///< the searched target was turned 90° (mirror-plane alignment)
  double energy = 0.0;
  CorrespondenceEnergy terms;
  std::size_t levels = 0;  ///< source groups assigned (search tree depth)
  std::size_t energy_evaluations = 0;
  std::size_t gated_centre = 0;     ///< candidates dropped by the centre-distance gate
  std::size_t gated_increment = 0;  ///< candidates dropped by the energy-increment gate
  std::size_t gated_size = 0;       ///< candidates dropped by the curve size-ratio gate
  /// Levels where every candidate failed a gate and the best ungated candidates were kept instead
  /// (the original returned a stale partial answer there).
  std::size_t fallback_levels = 0;
  bool operator==(const SearchRun&) const = default;
};

/// Result of one directed search: the best full state and its run record.
struct DirectedSearchResult {
  DeformedShape state;
  SearchRun run;
};

/// Beam search from `source` onto `target`: source groups in the fixed order of
/// ShapeSamples::search_order(), each assigned to one target group (every variant: clone split and,
/// for one curve → several curves, equal-length cuts); per expanded node the k best children by
/// absolute energy among those passing the gates (centre distance < centre_gate, curve member sizes
/// within size_gate of each other, increment < increment_gate), then the best K = max(global_width, target groups) per level.
/// When no child of a level passes the gates, the level falls back to the best ungated candidates (recorded in fallback_levels).
/// Ties break by parent, target group and variant order, so results are deterministic. Work ≤ levels × K × (target groups × 2)
/// evaluations. `only_groups`, when non-empty, restricts the search to those source groups (coarse mode). Thread-safe on shared
/// shapes: all state is local.
[[nodiscard]] DirectedSearchResult search_beam(const ShapeSamples& source, const ShapeSamples& target,
                                               const GeoTopoOptions& options, const std::vector<SearchGroupId>& only_groups = {});

/// Applies one assignment to `state`: deform_to_fit of the group, then propagation of the rest
/// (proximity BFS from the fixed parts, with symmetric siblings regenerated). The building block of
/// the search, exposed for tests and tools.
void apply_assignment(const ShapeSamples& source, const ShapeSamples& target, const GroupAssignment& assignment,
                      DeformedShape& state, bool use_symmetry);

}  // namespace topomorph
