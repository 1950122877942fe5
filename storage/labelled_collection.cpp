// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a labelled benchmark collection on disk.
#include "storage/labelled_collection.h"

#include <algorithm>
#include <map>

#include "core/common/errors.h"
#include "storage/labels_io.h"

namespace topomorph::storage {
namespace {

std::vector<std::filesystem::path> sorted_entries(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) out.push_back(entry.path());
  if (ec) throw MissingInput(dir.string() + ": cannot list the folder (" + ec.message() + ")");
  std::sort(out.begin(), out.end());  // directory order is unspecified; results must not depend on it
  return out;
}

}  // namespace

std::vector<LabelledShape> read_labelled_collection(const std::filesystem::path& dir, const ReadShapeOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw MissingInput(dir.string() + ": no such collection folder");
  std::vector<LabelledShape> shapes;
  for (const auto& folder : sorted_entries(dir)) {
    if (!std::filesystem::is_directory(folder, ec) || folder.filename().string().starts_with(".")) continue;
    // Stem → file, preferring the TopoBlender XML when both formats are present.
    std::map<std::string, std::filesystem::path> files;
    for (const auto& file : sorted_entries(folder)) {
      if (!std::filesystem::is_regular_file(file, ec) || !is_shape_file(file)) continue;
      auto [it, inserted] = files.emplace(file.stem().string(), file);
      if (!inserted && file.extension() == ".xml") it->second = file;
    }
    for (const auto& [stem, file] : files) {
      LabelledShape shape;
      shape.category = folder.filename().string();
      shape.file = file;
      shape.graph = read_shape(file, options);
      const auto labels_file = labels_path_for(file);
      if (!std::filesystem::exists(labels_file, ec))
        throw MissingInput(labels_file.string() + ": the labels of shape " + file.string() + " do not exist");
      shape.labels = read_labels(labels_file, shape.graph);
      shapes.push_back(std::move(shape));
    }
  }
  if (shapes.empty())
    throw FormatError(dir.string() + ": no shapes (expected " + dir.string() + "/<category>/<name>.xml with .labels beside)");
  return shapes;
}

}  // namespace topomorph::storage
