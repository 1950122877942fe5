// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what is known of a store's shapes besides their graphs — each shape's category and its
// ground-truth part labels — found from the source paths the store records (analyses score against
// them; a store is analysed whether or not they are found).
#pragma once

#include <string>
#include <vector>

#include "core/graph/part_labels.h"
#include "core/graph/structure_graph.h"
#include "storage/allpairs_manifest.h"

namespace topomorph::storage {

/// Where a store's categories came from.
enum class CategorySource {
  None,            ///< unknown: every shape's category is empty
  CollectionFile,  ///< a `topomorph generate` collection.json in the shapes' folder or above it
  Folders,         ///< the first folder of each source path below the folder all shapes share
};
[[nodiscard]] const char* to_string(CategorySource source);

struct StoreLabels {
  std::vector<std::string> categories;  ///< per shape; empty = unknown
  CategorySource category_source = CategorySource::None;
  std::string category_file;  ///< the collection.json read (CategorySource::CollectionFile)
  /// Per shape its part labels, when every shape's `.labels` file (beside its source file) was found
  /// and read; empty otherwise (scores need every shape's labels).
  std::vector<PartLabels> part_labels;
  std::size_t labels_found = 0;  ///< shapes whose labels file exists
  std::string labels_problem;    ///< why part_labels is empty (none found, one unreadable, ...); empty when read
};

/// Categories and part labels of the shapes of `manifest` (graphs: the shapes parsed from it, for
/// the part names labels files use). Categories: a collection.json (format "topomorph-collection")
/// in the folder all source paths share or in one of its two parents, naming every shape with a
/// category, wins; else, when the shapes lie in several folders, the first folder of each path below
/// the shared one (a shape directly in the shared folder has none); else none. Part labels: the
/// `.labels` file beside each source path (storage/labels_io.h). Relative source paths are taken
/// from the current folder. Nothing here throws on a missing or unreadable file: it is reported in
/// labels_problem and the labels are left out.
/// \pre graphs.size() == manifest.shapes.size() (checked: InvalidInput)
[[nodiscard]] StoreLabels find_store_labels(const AllPairsManifest& manifest, const std::vector<StructureGraph>& graphs);

/// Every shape of `manifest` parsed from its native graph text. \throw StoreError naming the shape
[[nodiscard]] std::vector<StructureGraph> store_graphs(const AllPairsManifest& manifest);

}  // namespace topomorph::storage
