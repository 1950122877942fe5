// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/graph/symmetry_group.h"

namespace topomorph {
const char* to_string(SymmetryKind kind) {
  switch (kind) {
    case SymmetryKind::Reflection:
      return "reflection";
    case SymmetryKind::Rotation:
      return "rotation";
    case SymmetryKind::Translation:
      return "translation";
    case SymmetryKind::Unknown:
      break;
  }
  return "unknown";
}
}  // namespace topomorph
