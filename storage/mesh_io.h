// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the front door for mesh files; dispatches by extension to obj_io, ply_io and off_io.
#pragma once

#include <filesystem>
#include <vector>

#include "core/geometry/triangle_mesh.h"
#include "core/ingest/part_mesh.h"

namespace topomorph::storage {

/// True for the extensions read_mesh understands: .obj, .ply, .off (any case).
[[nodiscard]] bool is_mesh_file(const std::filesystem::path& path);

/// Reads one mesh by extension (.obj, .ply, .off; case-insensitive).
/// \throw MissingInput  the file does not exist or cannot be opened
/// \throw FormatError   an unknown extension or malformed content (the message names the file)
[[nodiscard]] TriangleMesh read_mesh(const std::filesystem::path& path);

/// Reads one OBJ or PLY file whose groups / objects (OBJ, see read_obj_parts) or per-face part
/// numbers (PLY, see read_ply_parts) are the parts of one shape; a file without any is one part
/// named by its stem. \throw MissingInput, FormatError (also for .off and unknown extensions).
[[nodiscard]] std::vector<PartMesh> read_mesh_parts(const std::filesystem::path& path);

/// The part meshes of one segmented shape: a folder holding one mesh file per part (.obj, .ply,
/// .off directly inside it, in file-name order; the stem is the part name, the source the file
/// path), or one OBJ / PLY file whose groups are the parts (read_mesh_parts).
/// \throw MissingInput  `input` does not exist
/// \throw FormatError   a malformed file, a folder without mesh files, or two files of one stem
[[nodiscard]] std::vector<PartMesh> read_part_meshes(const std::filesystem::path& input);

/// Writes a mesh by extension (.obj text or .ply binary), atomically.
/// \throw CannotCreate for another extension or an uncreatable file; IoError when writing fails.
void write_mesh(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace topomorph::storage
