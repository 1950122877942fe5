// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: Wavefront OBJ meshes (the per-part meshes of TopoBlender shapes).
#pragma once

#include <filesystem>
#include <string_view>

#include "core/geometry/triangle_mesh.h"

namespace topomorph::storage {

/// Parses OBJ text: `v x y z` and `f` records (polygons fan-triangulated; `i/j/k` and negative
/// indices accepted); other records are ignored. `name` is used in messages.
/// \throw FormatError naming `name`, the line and the record.
[[nodiscard]] TriangleMesh parse_obj(std::string_view text, std::string_view name);

/// Reads an OBJ file. \throw MissingInput, FormatError.
[[nodiscard]] TriangleMesh read_obj(const std::filesystem::path& path);

/// OBJ text of a mesh (exact numbers), optionally under a `g` group name.
[[nodiscard]] std::string format_obj(const TriangleMesh& mesh, std::string_view group = {});

/// Writes an OBJ file atomically. \throw CannotCreate, IoError.
void write_obj(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace topomorph::storage
