// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: proximity propagation (thesis §3.5 "Structure preservation"; ALGORITHM-NOTES
// "Propagation"; the code's PropagateProximity).
#pragma once

#include <cstdint>
#include <vector>

#include "core/geotopo/deformed_shape.h"
#include "core/geotopo/shape_samples.h"

namespace topomorph {

/// Scratch of one propagation; owned by the caller, reused (grows once).
struct PropagationScratch {
  std::vector<std::int32_t> level;
  std::vector<std::uint8_t> placed;
  std::vector<PartId> frontier, next;
  std::vector<Vec3> buffer;
  struct Constraint {
    Vec3 now;      ///< current contact point on the part
    Vec3 wanted;   ///< neighbour's contact point + the original displacement
    PartCoord at;  ///< contact coordinate on the part
  };
  std::vector<Constraint> constraints;
};

/// Moves every part that is not fixed, breadth-first from the fixed parts (fixed parts never move):
/// each reached part gets the constraints of its contacts with parts placed at earlier levels
/// (neighbour contact point + the source's original contact displacement) and is moved by
/// 1 constraint: translation; 2+: a two-handle similarity on the two constraints farthest apart in
/// parameters (translation by the mean when they are < 0.2 apart); sheets with ≥ 3: the
/// least-squares similarity of all constraints (in place of the code's mean-value cage).
/// With `use_symmetry`, the first member of a group reached re-generates its siblings
/// (propagate_symmetry), which then count as placed. Parts not connected to a fixed part stay.
/// Marks every part it moves. O(parts + contacts) per call.
void propagate_proximity(const ShapeSamples& shape, DeformedShape& state, PropagationScratch& scratch, bool use_symmetry);

}  // namespace topomorph
