// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: Wavefront OBJ meshes.
#include "storage/obj_io.h"

#include <map>
#include <string>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/text_parse.h"

namespace topomorph::storage {
namespace {

// One pass over OBJ text: vertices go into `vertices`; every face (fan-triangulated) and every
// `g` / `o` record is handed to the callbacks with its line. Shared by the single-mesh and the
// parts readers so both accept exactly the same records.
template <typename OnFace, typename OnName>
void scan_obj(std::string_view text, std::string_view name, std::vector<Vec3>& vertices, OnFace&& on_face, OnName&& on_name) {
  std::size_t line_no = 0;
  std::size_t pos = 0;
  auto fail = [&](const std::string& what) -> FormatError {
    return FormatError(std::string(name) + ":" + std::to_string(line_no) + ": " + what);
  };
  while (pos <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    const auto tokens = detail::split_whitespace(line);
    if (tokens.empty() || tokens[0].starts_with('#')) continue;
    if (tokens[0] == "v") {
      if (tokens.size() < 4) throw fail("vertex needs 3 coordinates");
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const auto value = detail::parse_double(tokens[static_cast<std::size_t>(k) + 1]);
        if (!value)
          throw fail("vertex coordinate '" + std::string(tokens[static_cast<std::size_t>(k) + 1]) + "' is not a number");
        p[k] = *value;
      }
      if (!p.allFinite()) throw fail("vertex coordinate is not finite");
      vertices.push_back(p);
    } else if (tokens[0] == "f") {
      if (tokens.size() < 4) throw fail("face needs at least 3 vertices");
      std::vector<std::uint32_t> corners;
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        const std::string_view index_text = tokens[k].substr(0, tokens[k].find('/'));
        const bool negative = index_text.starts_with('-');
        const auto index = detail::parse_integer(negative ? index_text.substr(1) : index_text);
        if (!index || *index == 0) throw fail("face index '" + std::string(tokens[k]) + "' is not a vertex number");
        const long long n = static_cast<long long>(vertices.size());
        const long long resolved = negative ? n - *index : *index - 1;
        if (resolved < 0 || resolved >= n)
          throw fail("face index " + std::string(index_text) + " names a vertex not defined before it (" + std::to_string(n) +
                     " so far)");
        corners.push_back(static_cast<std::uint32_t>(resolved));
      }
      for (std::size_t k = 1; k + 1 < corners.size(); ++k)
        on_face(std::array<std::uint32_t, 3>{corners[0], corners[k], corners[k + 1]});
    } else if (tokens[0] == "g" || tokens[0] == "o") {
      on_name(tokens[0][0], tokens.size() > 1 ? tokens[1] : std::string_view{});
    }
    if (eol == text.size()) break;
  }
}

}  // namespace

TriangleMesh parse_obj(std::string_view text, std::string_view name) {
  TriangleMesh mesh;
  scan_obj(
      text, name, mesh.vertices, [&](const std::array<std::uint32_t, 3>& f) { mesh.faces.push_back(f); },
      [](char, std::string_view) {});
  return mesh;
}

TriangleMesh read_obj(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  if (bytes.find('\0') != std::string::npos) throw FormatError(path.string() + ": not a text OBJ file (binary data)");
  return parse_obj(bytes, path.string());
}

std::vector<PartMesh> parse_obj_parts(std::string_view text, std::string_view name, std::string_view fallback) {
  // Objects win over groups: a first pass only looks for `o` records.
  bool has_objects = false;
  {
    std::vector<Vec3> scratch;
    scan_obj(
        text, name, scratch, [](const std::array<std::uint32_t, 3>&) {},
        [&](char kind, std::string_view) { has_objects |= kind == 'o'; });
  }
  const char part_record = has_objects ? 'o' : 'g';
  const char* record_word = has_objects ? "object" : "group";

  std::vector<Vec3> vertices;
  std::vector<std::string> order;                                             // part names, first appearance
  std::map<std::string, std::vector<std::array<std::uint32_t, 3>>> faces_of;  // global vertex indices
  std::string current(fallback);
  scan_obj(
      text, name, vertices,
      [&](const std::array<std::uint32_t, 3>& f) {
        auto [it, inserted] = faces_of.try_emplace(current);
        if (inserted) order.push_back(current);
        it->second.push_back(f);
      },
      [&](char kind, std::string_view part) {
        if (kind == part_record) current = part.empty() ? std::string(fallback) : std::string(part);
      });
  if (order.empty()) throw FormatError(std::string(name) + ": no faces, so no part meshes");

  std::vector<PartMesh> parts;
  for (const std::string& part_name : order) {
    PartMesh part;
    part.name = part_name;
    part.source = std::string(name) + " " + record_word + " '" + part_name + "'";
    std::map<std::uint32_t, std::uint32_t> local;
    for (const auto& f : faces_of[part_name]) {
      std::array<std::uint32_t, 3> g{};
      for (int k = 0; k < 3; ++k) {
        const auto [it, inserted] = local.try_emplace(f[k], static_cast<std::uint32_t>(part.mesh.vertices.size()));
        if (inserted) part.mesh.vertices.push_back(vertices[f[k]]);
        g[k] = it->second;
      }
      part.mesh.faces.push_back(g);
    }
    parts.push_back(std::move(part));
  }
  return parts;
}

std::vector<PartMesh> read_obj_parts(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  if (bytes.find('\0') != std::string::npos) throw FormatError(path.string() + ": not a text OBJ file (binary data)");
  return parse_obj_parts(bytes, path.string(), path.stem().string());
}

std::string format_obj(const TriangleMesh& mesh, std::string_view group) {
  std::string out = "# NV = " + std::to_string(mesh.vertices.size()) + " NF = " + std::to_string(mesh.faces.size()) + "\n";
  if (!group.empty()) out += "g " + std::string(group) + "\n";
  for (const Vec3& v : mesh.vertices)
    out += "v " + exact_number(v.x()) + " " + exact_number(v.y()) + " " + exact_number(v.z()) + "\n";
  for (const auto& f : mesh.faces)
    out += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  return out;
}

void write_obj(const TriangleMesh& mesh, const std::filesystem::path& path) { write_file_atomically(path, format_obj(mesh)); }

}  // namespace topomorph::storage
