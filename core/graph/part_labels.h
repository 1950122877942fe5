// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: ground-truth semantic labels of parts, for evaluation only (never read by a matcher).
#pragma once

#include <string>

#include "core/common/ids.h"

namespace topomorph {

/// One hierarchical label per part, indexed by PartId: a dot path from coarse to fine,
/// e.g. "leg.front.left", "back.slat", "wheel.rear.left". Same size as the graph's parts.
using PartLabels = IdVector<PartId, std::string>;

}  // namespace topomorph
