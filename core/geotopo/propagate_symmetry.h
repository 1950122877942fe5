// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: symmetry propagation (thesis §3.5 "Structure preservation"; ALGORITHM-NOTES
// "Propagation"; the code's PropagateSymmetry).
#pragma once

#include <vector>

#include "core/geotopo/deformed_shape.h"
#include "core/geotopo/shape_samples.h"

namespace topomorph {

/// Re-applies group g's generator to its member `representative` (current geometry) and refits every
/// other member that is neither fixed nor flagged in `skip` (indexed by part): reflection mirrors
/// about the stored plane normal through the midpoint of the current separation; rotation turns by
/// each member's original angle about the axis through the representative's centre plus its
/// original offset to the group centroid; translation copies the centred shape to each member's
/// current centre. Members are refitted (orientation by proximity, resampled to their own control
/// count). Unknown-kind groups and single parts are left alone. Placed members are flagged in `skip`.
/// `buffer` is scratch (grows once).
void propagate_symmetry(const ShapeSamples& shape, SearchGroupId g, PartId representative, DeformedShape& state,
                        std::vector<std::uint8_t>& skip, std::vector<Vec3>& buffer);

}  // namespace topomorph
