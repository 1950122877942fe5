// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: symmetry groups of parts (thesis §3.3: graph nodes of the correspondence search).
#pragma once

#include <vector>

#include "core/common/ids.h"
#include "core/common/math.h"

namespace topomorph {

enum class SymmetryKind { Reflection, Rotation, Translation, Unknown };

/// The transformation that generates a group from one representative member.
/// Reflection: plane through `point` with unit `normal`. Rotation: axis through `point` along unit
/// `axis`, `order` members. Translation: step `translation` (metres) between consecutive members.
struct SymmetryGenerator {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();
  Vec3 axis = Vec3::UnitZ();
  int order = 1;
  Vec3 translation = Vec3::Zero();
  bool operator==(const SymmetryGenerator&) const = default;
};

/// A set of >= 2 parts related by one symmetry; members ordered as in the file (translation groups
/// are additionally sortable along their line by callers that need it).
struct SymmetryGroup {
  std::vector<PartId> members;
  SymmetryKind kind = SymmetryKind::Unknown;
  SymmetryGenerator generator;
  bool operator==(const SymmetryGroup&) const = default;
};

[[nodiscard]] const char* to_string(SymmetryKind kind);

}  // namespace topomorph
