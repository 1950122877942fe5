// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the front door for mesh files.
#include "storage/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "core/common/errors.h"
#include "storage/obj_io.h"
#include "storage/off_io.h"
#include "storage/ply_io.h"

namespace topomorph::storage {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

bool is_mesh_file(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".obj" || ext == ".ply" || ext == ".off";
}

TriangleMesh read_mesh(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return read_obj(path);
  if (ext == ".ply") return read_ply(path);
  if (ext == ".off") return read_off(path);
  throw FormatError(path.string() + ": unknown mesh format '" + ext + "' (expected .obj, .ply or .off)");
}

std::vector<PartMesh> read_mesh_parts(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return read_obj_parts(path);
  if (ext == ".ply") return read_ply_parts(path);
  throw FormatError(path.string() +
                    ": a shape in one mesh file must be .obj (groups or objects) or .ply (per-face part numbers), not '" + ext +
                    "'");
}

std::vector<PartMesh> read_part_meshes(const std::filesystem::path& input) {
  std::error_code ec;
  if (!std::filesystem::exists(input, ec)) throw MissingInput(input.string() + ": does not exist");
  if (!std::filesystem::is_directory(input, ec)) return read_mesh_parts(input);
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(input, ec))
    if (entry.is_regular_file(ec) && is_mesh_file(entry.path())) files.push_back(entry.path());
  if (ec) throw MissingInput(input.string() + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw FormatError(input.string() + ": no part meshes (.obj, .ply or .off files) in the folder");
  std::vector<PartMesh> parts;
  for (const auto& file : files) {
    const std::string stem = file.stem().string();
    for (const PartMesh& p : parts)
      if (p.name == stem)
        throw FormatError(input.string() + ": two mesh files for part '" + stem + "' (" + p.source + ", " + file.string() + ")");
    parts.push_back({stem, file.string(), read_mesh(file)});
  }
  return parts;
}

void write_mesh(const TriangleMesh& mesh, const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj")
    write_obj(mesh, path);
  else if (ext == ".ply")
    write_ply(mesh, path);
  else
    throw CannotCreate(path.string() + ": unknown mesh format '" + ext + "' (expected .obj or .ply)");
}

}  // namespace topomorph::storage
