// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the front door for shape files; dispatches by extension to the per-format files.
#pragma once

#include <filesystem>

#include "core/graph/structure_graph.h"

namespace topomorph::storage {

/// How meshes referenced by a shape file are treated.
struct ReadShapeOptions {
  bool load_meshes = true;            ///< read each part's OBJ (path relative to the shape file)
  bool require_meshes = true;         ///< a referenced mesh that is missing is an error
  std::size_t surface_samples = 256;  ///< area-proportional samples per part, beyond its vertices
  bool validate = true;               ///< reject graphs that validate() finds problems in
};

/// Reads a shape: `.xml` (TopoBlender graph) or `.json` (native graph). The graph is validated and
/// its symmetry groups are analysed; its name is the file stem. With options.validate off, a graph
/// that parses but breaks structural rules (see validate()) is returned for the caller to inspect.
/// \throw MissingInput  the file or a required mesh does not exist or cannot be opened
/// \throw FormatError   malformed content; the message names the file, line and element or id
[[nodiscard]] StructureGraph read_shape(const std::filesystem::path& path, const ReadShapeOptions& options = {});

/// Writes a shape by extension (`.xml` or `.json`), atomically: a temporary file is written,
/// flushed and renamed, so an existing file is never left half-written. Meshes are not written.
/// \throw CannotCreate / IoError  the file cannot be created or written
void write_shape(const StructureGraph& graph, const std::filesystem::path& path);

/// True for the extensions read_shape understands.
[[nodiscard]] bool is_shape_file(const std::filesystem::path& path);

}  // namespace topomorph::storage
