// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a labelled benchmark collection on disk — DIR/<category>/<name>.xml (or .json) with
// DIR/<category>/<name>.labels beside each shape (the layout `topomorph generate` writes).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/graph/part_labels.h"
#include "core/graph/structure_graph.h"
#include "storage/shape_io.h"

namespace topomorph::storage {

/// One shape of a collection with its ground-truth labels.
struct LabelledShape {
  std::string category;        ///< the folder the shape is in
  std::filesystem::path file;  ///< the shape file
  StructureGraph graph;        ///< name = file stem
  PartLabels labels;           ///< one label per part
};

/// Reads every shape file below each sub-folder of `dir` (its category; found by
/// find_shape_files, so hidden folders are skipped, the XML wins over a JSON twin and names must be
/// unique; files at the top level such as collection.json are ignored) and its labels file.
/// Sorted by category, then name.
/// \throw MissingInput  `dir` or a labels file does not exist
/// \throw FormatError   a malformed shape or labels file, or no shapes at all
[[nodiscard]] std::vector<LabelledShape> read_labelled_collection(const std::filesystem::path& dir,
                                                                  const ReadShapeOptions& options = {});

}  // namespace topomorph::storage
