// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: checks on generated meshes and groups shared by the synthetic tests.
#pragma once

#include <map>
#include <utility>

#include "core/common/errors.h"
#include "core/geometry/triangle_mesh.h"

namespace topomorph::testing {

/// True when every directed edge appears exactly once and its reverse exactly once: a closed,
/// consistently oriented (edge-manifold) surface.
[[nodiscard]] inline bool is_closed_and_oriented(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end() || reverse->second != 1) return false;
  }
  return !mesh.faces.empty();
}

}  // namespace topomorph::testing
