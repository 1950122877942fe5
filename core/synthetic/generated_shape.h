// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what a procedural generator returns, and the options every category shares
// (issue 3: benchmark collections with ground truth; thesis §3.6 for the categories).
#pragma once

#include <cstdint>

#include "core/graph/part_labels.h"
#include "core/graph/structure_graph.h"

namespace topomorph {

/// Options every category generator takes.
struct ShapeOptions {
  /// Off (default): every control point gets seeded Gaussian noise of `noise` metres RMS (about
  /// 1 mm, as real models are never exactly flat or straight), after the symmetric construction, so
  /// symmetry holds to about a millimetre. On: no noise — sheets exactly planar and straight parts
  /// exactly straight (a robustness variant: degenerate boxes with zero extent occur).
  bool exact = false;
  double noise = 0.001;  ///< RMS length of the per-control displacement, metres, >= 0 (ignored when exact)
  /// With probability 0.5 (seeded) the whole shape is turned 180° about the z axis through the
  /// origin, so "front" is +y instead of −y (GeoTopo's benchmark, issue 4: "random 180° turns").
  /// Labels keep the shape's own front/back/left/right.
  bool random_turns = true;
};

/// One generated shape: the structural graph (opaque part ids p00, p01, ..., one closed mesh per
/// part, contacts with coinciding coordinates, detected symmetry groups) and its ground truth.
struct GeneratedShape {
  StructureGraph graph;
  PartLabels labels;    ///< dot path per part, coarse → fine ("leg.front.left"); same size as parts
  bool turned = false;  ///< whether the random 180° turn was applied
};

}  // namespace topomorph
