// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a collection of shape files on disk — a folder searched recursively — read into
// graphs ordered by name (the shape ids of every run over it).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/graph/structure_graph.h"
#include "storage/allpairs_manifest.h"
#include "storage/shape_io.h"

namespace topomorph::storage {

/// Shape files under `collection` (a folder, searched recursively, or a file inside it such as its
/// collection.json, whose folder is used). Hidden entries, meshes, labels and collection.json are
/// not shapes; collection.json's content is not read (the shapes themselves are the collection, and
/// stores fingerprint their content). One file per name (the file stem); the same shape as .xml
/// and .json side by side counts once (the XML), and two such files that describe different shapes
/// are refused. Ordered by name, so ids do not depend on the folder layout.
/// \throw InvalidInput naming both files of a duplicate name (or of a differing .xml/.json twin); MissingInput when the folder is
/// absent or holds no shapes
[[nodiscard]] std::vector<std::filesystem::path> find_shape_files(const std::filesystem::path& collection);

/// The shapes of a collection, ordered by name (= shape id).
struct ShapeCollection {
  std::vector<StructureGraph> graphs;
  std::vector<std::string> paths;
  std::vector<SkippedShape> skipped;  ///< unreadable files left out (skip_bad)
};

/// Reads every shape file of find_shape_files(). Unreadable files are an error listing each with
/// its reason, or with `skip_bad` are left out and returned in `skipped`.
/// \throw FormatError / MissingInput / InvalidInput; InvalidInput when fewer than `at_least` remain
[[nodiscard]] ShapeCollection read_shape_collection(const std::filesystem::path& collection, bool skip_bad,
                                                    std::size_t at_least = 2, const ReadShapeOptions& options = {});

}  // namespace topomorph::storage
