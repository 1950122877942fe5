// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the front door for shape files.
#include "storage/shape_io.h"

#include <algorithm>

#include "core/common/errors.h"
#include "core/graph/validate.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/native_graph.h"
#include "storage/obj_io.h"
#include "storage/topoblender_xml.h"

namespace topomorph::storage {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void load_meshes(StructureGraph& graph, const std::filesystem::path& shape_file, const ReadShapeOptions& options) {
  const std::filesystem::path dir = shape_file.parent_path();
  for (Part& part : graph.parts) {
    if (part.mesh_path.empty()) continue;
    const std::filesystem::path mesh_file = dir / part.mesh_path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(mesh_file, ec)) {
      if (!options.require_meshes) continue;
      throw MissingInput(shape_file.string() + ": node '" + part.name + "': mesh file '" + mesh_file.string() +
                         "' does not exist");
    }
    try {
      part.mesh = read_obj(mesh_file);
    } catch (const FormatError& e) {
      throw FormatError(shape_file.string() + ": node '" + part.name + "': " + e.what());
    }
    part.surface_samples = sample_surface(*part.mesh, options.surface_samples);
  }
}

}  // namespace

bool is_shape_file(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".xml" || ext == ".json";
}

StructureGraph read_shape(const std::filesystem::path& path, const ReadShapeOptions& options) {
  const std::string ext = lower_extension(path);
  if (ext != ".xml" && ext != ".json")
    throw FormatError(path.string() + ": unknown shape format '" + ext + "' (expected .xml or .json)");
  const std::string bytes = read_file(path);
  if (bytes.find('\0') != std::string::npos) throw FormatError(path.string() + ": binary data, not a text shape file");
  StructureGraph graph;
  try {
    graph = ext == ".xml" ? parse_topoblender_xml(bytes, path.string()) : parse_native_graph(bytes, path.string());
  } catch (const InvalidInput& e) {
    // Geometry constructors reject what a parser let through; keep the file in the message.
    throw FormatError(path.string() + ": " + e.what());
  }
  graph.name = path.stem().string();
  if (ext == ".xml") detect_symmetries(graph);
  if (const auto issues = options.validate ? validate(graph) : std::vector<ValidationIssue>{}; !issues.empty()) {
    std::string message = path.string() + ": invalid shape graph:";
    for (const auto& issue : issues) message += "\n  " + issue.text();
    throw FormatError(message);
  }
  if (options.load_meshes) load_meshes(graph, path, options);
  return graph;
}

void write_shape(const StructureGraph& graph, const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".xml")
    write_file_atomically(path, format_topoblender_xml(graph));
  else if (ext == ".json")
    write_file_atomically(path, format_native_graph(graph));
  else
    throw CannotCreate(path.string() + ": unknown shape format '" + ext + "' (expected .xml or .json)");
}

}  // namespace topomorph::storage
