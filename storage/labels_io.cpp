// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: ground-truth part labels on disk.
#include "storage/labels_io.h"

#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/json_fields.h"

namespace topomorph::storage {

std::filesystem::path labels_path_for(const std::filesystem::path& shape_file) {
  std::filesystem::path p = shape_file;
  p.replace_extension(".labels");
  return p;
}

PartLabels parse_labels(std::string_view text, std::string_view name, const StructureGraph& graph) {
  const std::string where(name);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for overflowing numbers
    throw FormatError(where + ": not valid JSON (" + e.what() + ")");
  }
  if (member_or<std::string>(doc, "format", "") != "topomorph-labels")
    throw FormatError(where + ": not a topomorph-labels document");
  if (!doc.contains("version") || doc["version"] != 1) throw FormatError(where + ": version: unsupported (this build reads 1)");
  if (!doc.contains("labels") || !doc["labels"].is_object())
    throw FormatError(where + ": labels: expected an object of part id → label");
  PartLabels labels(graph.part_count());
  for (const auto& [part, label] : doc["labels"].items()) {
    const auto id = graph.find_part(part);
    if (!id) throw FormatError(where + ": labels: part '" + part + "' is not in shape '" + graph.name + "'");
    if (!label.is_string() || label.get<std::string>().empty())
      throw FormatError(where + ": labels." + part + ": expected a non-empty label");
    labels[*id] = label.get<std::string>();
  }
  for (PartId p : graph.parts.ids())
    if (labels[p].empty()) throw FormatError(where + ": labels: part '" + graph.parts[p].name + "' has no label");
  return labels;
}

PartLabels read_labels(const std::filesystem::path& path, const StructureGraph& graph) {
  return parse_labels(read_file(path), path.string(), graph);
}

std::string format_labels(const PartLabels& labels, const StructureGraph& graph) {
  nlohmann::ordered_json doc;
  doc["format"] = "topomorph-labels";
  doc["version"] = 1;
  doc["shape"] = graph.name;
  doc["labels"] = nlohmann::ordered_json::object();
  for (PartId p : graph.parts.ids()) doc["labels"][graph.parts[p].name] = labels[p];
  return doc.dump(1) + "\n";
}

void write_labels(const PartLabels& labels, const StructureGraph& graph, const std::filesystem::path& path) {
  write_file_atomically(path, format_labels(labels, graph));
}

}  // namespace topomorph::storage
