// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a labelled benchmark collection on disk (found by the one collection finder).
#include "storage/labelled_collection.h"

#include <algorithm>
#include <iterator>

#include "core/common/errors.h"
#include "storage/labels_io.h"
#include "storage/shape_collection.h"

namespace topomorph::storage {

std::vector<LabelledShape> read_labelled_collection(const std::filesystem::path& dir, const ReadShapeOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw MissingInput(dir.string() + ": no such collection folder");
  std::vector<LabelledShape> shapes;
  for (const auto& file : find_shape_files(dir)) {
    // The category is the first folder below `dir`; shape files at the top level have none.
    const std::filesystem::path relative = std::filesystem::relative(file, dir, ec);
    if (ec || std::distance(relative.begin(), relative.end()) < 2) continue;
    LabelledShape shape;
    shape.category = relative.begin()->string();
    shape.file = file;
    shape.graph = read_shape(file, options);
    const auto labels_file = labels_path_for(file);
    if (!std::filesystem::exists(labels_file, ec))
      throw MissingInput(labels_file.string() + ": the labels of shape " + file.string() + " do not exist");
    shape.labels = read_labels(labels_file, shape.graph);
    shapes.push_back(std::move(shape));
  }
  if (shapes.empty())
    throw FormatError(dir.string() + ": no shapes (expected " + dir.string() + "/<category>/<name>.xml with .labels beside)");
  std::stable_sort(shapes.begin(), shapes.end(),
                   [](const LabelledShape& a, const LabelledShape& b) { return a.category < b.category; });
  return shapes;
}

}  // namespace topomorph::storage
