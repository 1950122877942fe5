// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: ground-truth part labels on disk, `<shape stem>.labels` beside the shape file (JSON):
//   {"format": "topomorph-labels", "version": 1, "shape": "chair_003",
//    "labels": {"p00": "seat", "p01": "leg.front.left", ...}}
#pragma once

#include <filesystem>
#include <string_view>

#include "core/graph/part_labels.h"
#include "core/graph/structure_graph.h"

namespace topomorph::storage {

/// The labels file that belongs to a shape file: same folder, same stem, extension `.labels`.
[[nodiscard]] std::filesystem::path labels_path_for(const std::filesystem::path& shape_file);

/// Parses labels for `graph`: every part must have exactly one non-empty label.
/// \throw FormatError naming `name` and the part id (missing, unknown or empty labels).
[[nodiscard]] PartLabels parse_labels(std::string_view text, std::string_view name, const StructureGraph& graph);

/// \throw MissingInput, FormatError.
[[nodiscard]] PartLabels read_labels(const std::filesystem::path& path, const StructureGraph& graph);

/// The JSON text of labels (part ids in graph order).
[[nodiscard]] std::string format_labels(const PartLabels& labels, const StructureGraph& graph);

/// Writes atomically. \throw CannotCreate, IoError.
void write_labels(const PartLabels& labels, const StructureGraph& graph, const std::filesystem::path& path);

}  // namespace topomorph::storage
