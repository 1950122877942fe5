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
