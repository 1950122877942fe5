// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: Wavefront OBJ meshes (the per-part meshes of TopoBlender shapes).
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "core/geometry/triangle_mesh.h"
#include "core/ingest/part_mesh.h"

namespace topomorph::storage {

/// Parses OBJ text: `v x y z` and `f` records (polygons fan-triangulated; `i/j/k` and negative
/// indices accepted); other records are ignored. `name` is used in messages.
/// \throw FormatError naming `name`, the line and the record.
[[nodiscard]] TriangleMesh parse_obj(std::string_view text, std::string_view name);

/// Reads an OBJ file. \throw MissingInput, FormatError.
[[nodiscard]] TriangleMesh read_obj(const std::filesystem::path& path);

/// Parses OBJ text whose groups or objects are the parts of one shape. When the file has any `o`
/// record, each object is a part (`g` records are then ignored); otherwise each `g` group is a part
/// (the first name of a `g` line). Faces before the first name belong to a part named `fallback`.
/// A name that reappears continues its part. Each part keeps only the vertices its faces use,
/// renumbered in order of first use; parts without faces are dropped. Parts are in order of first
/// appearance; `source` of each is "<name> group|object '<part>'".
/// \throw FormatError naming `name`, the line and the record (as parse_obj), or when no face exists.
[[nodiscard]] std::vector<PartMesh> parse_obj_parts(std::string_view text, std::string_view name, std::string_view fallback);

/// Reads an OBJ file's groups or objects as parts (see parse_obj_parts; `fallback` is the stem).
/// \throw MissingInput, FormatError.
[[nodiscard]] std::vector<PartMesh> read_obj_parts(const std::filesystem::path& path);

/// OBJ text of a mesh (exact numbers), optionally under a `g` group name.
[[nodiscard]] std::string format_obj(const TriangleMesh& mesh, std::string_view group = {});

/// Writes an OBJ file atomically. \throw CannotCreate, IoError.
void write_obj(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace topomorph::storage
