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
namespace fs = std::filesystem;
namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string part_where(const StructureGraph& g, PartId p) {
  return "part " + std::to_string(p.index()) + " '" + g.parts[p].name + "'";
}

/// True when `inner` is `outer` or below it (both absolute and normal).
bool is_within(const fs::path& inner, const fs::path& outer) {
  const fs::path relative = inner.lexically_relative(outer);
  return !relative.empty() && *relative.begin() != "..";
}

/// The folder a shape file's relative references start from.
fs::path folder_of(const fs::path& shape_file) {
  const fs::path dir = shape_file.parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

/// Checks each mesh reference and loads the meshes (no samples yet). A reference that leaves the
/// folder tree is an issue and is not opened.
void load_meshes(ShapeReport& report, const fs::path& shape_file, const ReadShapeOptions& options) {
  StructureGraph& graph = report.graph;
  const fs::path dir = folder_of(shape_file);
  std::error_code ec;
  const fs::path real_dir = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  for (PartId id : graph.parts.ids()) {
    Part& part = graph.parts[id];
    if (part.mesh_path.empty()) continue;
    if (!options.allow_outside_meshes && !mesh_reference_is_inside(part.mesh_path)) {
      report.issues.push_back({part_where(graph, id), "mesh '" + part.mesh_path + "' lies outside the folder tree of " +
                                                          shape_file.filename().string() +
                                                          " (mesh references must stay below the shape file's folder; "
                                                          "--allow-outside-meshes reads it anyway)"});
      continue;
    }
    if (!options.load_meshes) continue;
    const fs::path mesh_file = shape_file.parent_path() / part.mesh_path;
    const std::string where = shape_file.string() + ": node '" + part.name + "': mesh file '" + mesh_file.string() + "'";
    if (fs::is_directory(mesh_file, ec)) throw MissingInput(where + " is a folder, not an OBJ file");
    if (!fs::is_regular_file(mesh_file, ec)) {
      if (!options.require_meshes) continue;
      throw MissingInput(
          where + (fs::exists(fs::symlink_status(mesh_file, ec)) ? " cannot be opened (not a regular file)" : " does not exist"));
    }
    if (!options.allow_outside_meshes) {
      const fs::path real = fs::weakly_canonical(fs::absolute(mesh_file, ec), ec);
      if (ec || !is_within(real, real_dir)) {
        report.issues.push_back({part_where(graph, id), "mesh '" + part.mesh_path + "' leads outside the folder tree of " +
                                                            shape_file.filename().string() + " through a symbolic link (to " +
                                                            real.string() + "; --allow-outside-meshes reads it anyway)"});
        continue;
      }
    }
    try {
      part.mesh = read_obj(mesh_file);
    } catch (const FormatError& e) {
      throw FormatError(shape_file.string() + ": node '" + part.name + "': " + e.what());
    }
  }
}

bool coordinates_bounded(const StructureGraph& graph) {
  for (const Part& p : graph.parts)
    for (const Vec3& c : p.controls())
      if (!c.allFinite() || c.cwiseAbs().maxCoeff() > kMaxCoordinate) return false;
  return true;
}

}  // namespace

bool is_shape_file(const fs::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".xml" || ext == ".json";
}

bool mesh_reference_is_inside(const std::string& mesh_path) {
  const fs::path p(mesh_path);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory()) return false;
  int depth = 0;
  for (const fs::path& element : p) {
    const std::string e = element.string();
    if (e == "..") {
      if (--depth < 0) return false;
    } else if (!e.empty() && e != ".") {
      ++depth;
    }
  }
  return true;
}

ShapeReport inspect_shape(const fs::path& path, const ReadShapeOptions& options) {
  // A folder is a missing shape file whatever its name (exit 66), not an unknown format.
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw MissingInput(path.string() + ": is a folder, not a shape file");
  const std::string ext = lower_extension(path);
  if (ext != ".xml" && ext != ".json")
    throw FormatError(path.string() + ": unknown shape format '" + ext + "' (expected .xml or .json)");
  const std::string bytes = read_file(path);
  if (bytes.find('\0') != std::string::npos) throw FormatError(path.string() + ": binary data, not a text shape file");
  ShapeReport report;
  try {
    report.graph = ext == ".xml" ? parse_topoblender_xml(bytes, path.string(), &report.issues)
                                 : parse_native_graph(bytes, path.string(), &report.issues);
  } catch (const InvalidInput& e) {
    // Geometry constructors reject what a parser let through; keep the file in the message.
    throw FormatError(path.string() + ": " + e.what());
  }
  report.graph.name = path.stem().string();
  // Estimated generators are only as good as the geometry: out-of-range coordinates are reported
  // by validate() below, and nothing is estimated from them.
  if (ext == ".xml" && coordinates_bounded(report.graph)) detect_symmetries(report.graph);
  load_meshes(report, path, options);
  for (ValidationIssue& issue : validate(report.graph)) report.issues.push_back(std::move(issue));
  return report;
}

StructureGraph read_shape(const fs::path& path, const ReadShapeOptions& options) {
  ShapeReport report = inspect_shape(path, options);
  if (options.validate && !report.issues.empty()) {
    std::string message = path.string() + ": invalid shape graph (" + std::to_string(report.issues.size()) + " problem" +
                          (report.issues.size() == 1 ? "" : "s") + "; `topomorph validate` lists them):";
    for (const auto& issue : report.issues) message += "\n  " + issue.text();
    throw FormatError(message);
  }
  if (options.load_meshes)
    for (Part& part : report.graph.parts)
      if (part.mesh) part.surface_samples = sample_surface(*part.mesh, options.surface_samples);
  return std::move(report.graph);
}

void write_shape(const StructureGraph& graph, const fs::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".xml")
    write_file_atomically(path, format_topoblender_xml(graph));
  else if (ext == ".json")
    write_file_atomically(path, format_native_graph(graph));
  else
    throw CannotCreate(path.string() + ": unknown shape format '" + ext + "' (expected .xml or .json)");
}

}  // namespace topomorph::storage
