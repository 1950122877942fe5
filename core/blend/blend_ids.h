// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: typed ids of the blending domain (thesis §4.4.4-4.4.5).
#pragma once

#include "core/common/ids.h"

namespace topomorph {

/// A node of the augmented graphs (one node set shared by Ĝ and Ĝ′, thesis §4.4.4).
using BlendNodeId = StrongId<struct BlendNodeTag>;
/// An edge of the augmented graphs.
using BlendEdgeId = StrongId<struct BlendEdgeTag>;
/// A per-part blend operation (BlendOp).
using BlendOpId = StrongId<struct BlendOpTag>;

}  // namespace topomorph
