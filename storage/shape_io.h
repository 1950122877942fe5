// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the front door for shape files; dispatches by extension to the per-format files.
#pragma once

#include <filesystem>
#include <vector>

#include "core/graph/structure_graph.h"
#include "core/graph/validate.h"

namespace topomorph::storage {

/// How meshes referenced by a shape file are treated.
struct ReadShapeOptions {
  bool load_meshes = true;            ///< read each part's OBJ (path relative to the shape file)
  bool require_meshes = true;         ///< a referenced mesh that is missing is an error
  std::size_t surface_samples = 256;  ///< area-proportional samples per part, beyond its vertices
  bool validate = true;               ///< reject graphs that validate() finds problems in
  /// Mesh references must stay inside the shape file's folder tree (no absolute paths, no `..`
  /// beyond it, no symbolic link leading out of it), so a shape file cannot make topomorph read
  /// /etc/passwd or another user's files; true lifts the rule (CLI: --allow-outside-meshes).
  bool allow_outside_meshes = false;
};

/// A shape file read as far as it can be, and what is wrong with it.
struct ShapeReport {
  StructureGraph graph;  ///< what parsed (edges and group members naming unknown ids left out)
  /// Every structural problem: references to unknown ids (as the reader found them), mesh
  /// references outside the folder tree, and validate()'s findings; empty = valid.
  std::vector<ValidationIssue> issues;
};

/// Reads a shape (`.xml` TopoBlender graph or `.json` native graph) for inspection: the graph that
/// parses plus every structural problem, without throwing for those. Meshes are loaded (per
/// options) from inside the folder tree only; surface samples are not taken.
/// \throw MissingInput  the file or a required mesh does not exist, is a folder, or cannot be opened
/// \throw FormatError   the file or a mesh cannot be parsed (malformed, not finite, entities, …)
[[nodiscard]] ShapeReport inspect_shape(const std::filesystem::path& path, const ReadShapeOptions& options = {});

/// Reads a shape: `.xml` (TopoBlender graph) or `.json` (native graph). The graph is validated and
/// its symmetry groups are analysed; its name is the file stem; meshes are loaded and sampled.
/// With options.validate off, the graph is returned whatever inspect_shape() found (edges and
/// members naming unknown ids left out), for callers that inspect it themselves.
/// \throw MissingInput  the file or a required mesh does not exist or cannot be opened
/// \throw FormatError   malformed content or an invalid graph; the message names the file, line and
///                      element or id, listing every structural problem
[[nodiscard]] StructureGraph read_shape(const std::filesystem::path& path, const ReadShapeOptions& options = {});

/// Writes a shape by extension (`.xml` or `.json`), atomically: a temporary file is written,
/// flushed and renamed, so an existing file is never left half-written. Meshes are not written.
/// \throw CannotCreate / IoError  the file cannot be created or written
void write_shape(const StructureGraph& graph, const std::filesystem::path& path);

/// True for the extensions read_shape understands.
[[nodiscard]] bool is_shape_file(const std::filesystem::path& path);

/// Whether `mesh_path` (as a shape file in `dir` references it) stays inside `dir`'s tree by its
/// text alone: relative, and no `..` climbing above `dir`. (Symbolic links are checked when the
/// mesh is opened.)
[[nodiscard]] bool mesh_reference_is_inside(const std::string& mesh_path);

}  // namespace topomorph::storage
