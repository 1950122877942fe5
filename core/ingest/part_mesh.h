// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: one part of a segmented shape as it arrives for ingestion — a name and its surface.
#pragma once

#include <string>

#include "core/geometry/triangle_mesh.h"

namespace topomorph {

/// A named part mesh: `name` becomes the part id (a file stem, an OBJ group or object name);
/// `source` names where it came from ("meshes/Seat.obj", "chair.obj group 'Seat'") for messages.
struct PartMesh {
  std::string name;
  std::string source;
  TriangleMesh mesh;  ///< V × 3 vertices (metres once units are applied), F × 3 faces
  bool operator==(const PartMesh&) const = default;
};

}  // namespace topomorph
