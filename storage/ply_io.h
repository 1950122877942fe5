// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: Stanford PLY meshes — read (ASCII and binary, either byte order) and written (binary).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/triangle_mesh.h"
#include "core/ingest/part_mesh.h"

namespace topomorph::storage {

/// Parses a PLY file's bytes: `vertex` x, y, z (any numeric type; other properties skipped) and
/// `face` `vertex_indices` (or `vertex_index`) lists, polygons fan-triangulated; other elements are
/// skipped. Formats ascii, binary_little_endian and binary_big_endian 1.0.
/// \throw FormatError naming `name` and the header line, element or record at fault (truncated
/// data, non-finite coordinates, indices out of range, no vertex element).
[[nodiscard]] TriangleMesh parse_ply(std::string_view bytes, std::string_view name);

/// Parses a PLY whose faces carry a part number (the first scalar face property named `part`,
/// `label`, `segment` or `group`): one part per distinct number, named by its decimal value, in
/// ascending order, each with only the vertices its faces use. Without such a property the whole
/// mesh is one part named `fallback`. \throw FormatError as parse_ply.
[[nodiscard]] std::vector<PartMesh> parse_ply_parts(std::string_view bytes, std::string_view name, std::string_view fallback);

/// Reads a PLY file. \throw MissingInput, FormatError.
[[nodiscard]] TriangleMesh read_ply(const std::filesystem::path& path);
/// Reads a PLY file's parts (see parse_ply_parts; `fallback` is the stem). \throw MissingInput, FormatError.
[[nodiscard]] std::vector<PartMesh> read_ply_parts(const std::filesystem::path& path);

/// Binary little-endian PLY bytes of a mesh: `double` x y z per vertex, `uchar`/`uint` face lists
/// (exact coordinates, compact enough for in-between meshes of 10⁵ faces).
[[nodiscard]] std::string format_ply(const TriangleMesh& mesh);

/// Writes a PLY file atomically (temporary file, fsync, rename). \throw CannotCreate, IoError.
void write_ply(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace topomorph::storage
