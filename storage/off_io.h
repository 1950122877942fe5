// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: Object File Format (OFF) meshes, read only.
#pragma once

#include <filesystem>
#include <string_view>

#include "core/geometry/triangle_mesh.h"

namespace topomorph::storage {

/// Parses OFF text: a header keyword `OFF` (or `COFF`, `NOFF`, `CNOFF`: colours and normals after
/// the coordinates are skipped), the counts `nv nf ne`, then nv vertex lines (x y z first) and nf
/// face lines `n i1 … in` (zero-based, polygons fan-triangulated, trailing colours skipped).
/// `#` starts a comment. \throw FormatError naming `name`, the line and the record.
[[nodiscard]] TriangleMesh parse_off(std::string_view text, std::string_view name);

/// Reads an OFF file. \throw MissingInput, FormatError.
[[nodiscard]] TriangleMesh read_off(const std::filesystem::path& path);

}  // namespace topomorph::storage
