// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: Stanford PLY meshes.
#include "storage/ply_io.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/text_parse.h"

namespace topomorph::storage {
namespace {

enum class Encoding { Ascii, LittleEndian, BigEndian };
enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<Scalar> scalar_of(std::string_view t) {
  if (t == "char" || t == "int8") return Scalar::Int8;
  if (t == "uchar" || t == "uint8") return Scalar::UInt8;
  if (t == "short" || t == "int16") return Scalar::Int16;
  if (t == "ushort" || t == "uint16") return Scalar::UInt16;
  if (t == "int" || t == "int32") return Scalar::Int32;
  if (t == "uint" || t == "uint32") return Scalar::UInt32;
  if (t == "float" || t == "float32") return Scalar::Float32;
  if (t == "double" || t == "float64") return Scalar::Float64;
  return std::nullopt;
}

std::size_t size_of(Scalar s) {
  switch (s) {
    case Scalar::Int8:
    case Scalar::UInt8:
      return 1;
    case Scalar::Int16:
    case Scalar::UInt16:
      return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32:
      return 4;
    case Scalar::Float64:
      return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  bool is_list = false;
  Scalar count_type = Scalar::UInt8;  // lists only
  Scalar type = Scalar::Float32;      // the value, or the list items
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
  std::size_t body = 0;  // offset of the first byte after end_header's newline
};

Header parse_header(std::string_view bytes, const std::string& name) {
  Header h;
  std::size_t pos = 0, line_no = 0;
  auto fail = [&](const std::string& what) {
    return FormatError(name + ": PLY header line " + std::to_string(line_no) + ": " + what);
  };
  bool has_format = false;
  while (true) {
    if (pos >= bytes.size()) throw FormatError(name + ": PLY header has no end_header");
    const std::size_t eol = std::min(bytes.find('\n', pos), bytes.size());
    std::string_view line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const auto t = detail::split_whitespace(line);
    if (line_no == 1) {
      if (t.size() != 1 || t[0] != "ply") throw FormatError(name + ": not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") break;
    if (t[0] == "format") {
      if (t.size() < 3 || t[2] != "1.0") throw fail("unsupported format line");
      if (t[1] == "ascii")
        h.encoding = Encoding::Ascii;
      else if (t[1] == "binary_little_endian")
        h.encoding = Encoding::LittleEndian;
      else if (t[1] == "binary_big_endian")
        h.encoding = Encoding::BigEndian;
      else
        throw fail("unknown format '" + std::string(t[1]) + "'");
      has_format = true;
    } else if (t[0] == "element") {
      if (t.size() != 3) throw fail("element needs a name and a count");
      const auto count = detail::parse_integer(t[2]);
      if (!count) throw fail("element count '" + std::string(t[2]) + "' is not a non-negative integer");
      h.elements.push_back({std::string(t[1]), static_cast<std::size_t>(*count), {}});
    } else if (t[0] == "property") {
      if (h.elements.empty()) throw fail("property before any element");
      Property p;
      if (t.size() == 5 && t[1] == "list") {
        const auto c = scalar_of(t[2]), v = scalar_of(t[3]);
        if (!c || !v || *c == Scalar::Float32 || *c == Scalar::Float64) throw fail("bad list property types");
        p = {std::string(t[4]), true, *c, *v};
      } else if (t.size() == 3) {
        const auto v = scalar_of(t[1]);
        if (!v) throw fail("unknown property type '" + std::string(t[1]) + "'");
        p = {std::string(t[2]), false, Scalar::UInt8, *v};
      } else {
        throw fail("malformed property line");
      }
      h.elements.back().properties.push_back(std::move(p));
    } else {
      throw fail("unknown header keyword '" + std::string(t[0]) + "'");
    }
  }
  if (!has_format) throw FormatError(name + ": PLY header has no format line");
  h.body = pos;
  return h;
}

// Reads values one at a time from the body, in the header's encoding.
class BodyReader {
 public:
  BodyReader(std::string_view bytes, std::size_t offset, Encoding encoding, std::string name)
      : bytes_(bytes), pos_(offset), encoding_(encoding), name_(std::move(name)) {}

  double read(Scalar type, const std::string& where) {
    if (encoding_ == Encoding::Ascii) {
      const std::size_t start = bytes_.find_first_not_of(" \t\r\n", pos_);
      if (start == std::string_view::npos) throw FormatError(name_ + ": PLY data ends early in " + where);
      std::size_t end = bytes_.find_first_of(" \t\r\n", start);
      if (end == std::string_view::npos) end = bytes_.size();
      const std::string_view token = bytes_.substr(start, end - start);
      pos_ = end;
      const auto value = detail::parse_double(token);
      if (!value) throw FormatError(name_ + ": PLY " + where + ": '" + std::string(token) + "' is not a number");
      return *value;
    }
    const std::size_t n = size_of(type);
    if (pos_ + n > bytes_.size()) throw FormatError(name_ + ": PLY data ends early in " + where);
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + pos_, n);
    pos_ += n;
    const bool swap = (encoding_ == Encoding::BigEndian) != (std::endian::native == std::endian::big);
    if (swap) std::reverse(raw, raw + n);
    switch (type) {
      case Scalar::Int8:
        return static_cast<double>(static_cast<std::int8_t>(raw[0]));
      case Scalar::UInt8:
        return static_cast<double>(raw[0]);
      case Scalar::Int16:
        return decode<std::int16_t>(raw);
      case Scalar::UInt16:
        return decode<std::uint16_t>(raw);
      case Scalar::Int32:
        return decode<std::int32_t>(raw);
      case Scalar::UInt32:
        return decode<std::uint32_t>(raw);
      case Scalar::Float32:
        return decode<float>(raw);
      case Scalar::Float64:
        return decode<double>(raw);
    }
    return 0.0;
  }

 private:
  template <typename T>
  static double decode(const unsigned char* raw) {
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return static_cast<double>(value);
  }
  std::string_view bytes_;
  std::size_t pos_;
  Encoding encoding_;
  std::string name_;
};

bool is_index_list(const Property& p) { return p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"); }
bool is_part_property(const Property& p) {
  return !p.is_list && (p.name == "part" || p.name == "label" || p.name == "segment" || p.name == "group");
}

struct PlyData {
  TriangleMesh mesh;
  bool has_parts = false;
  std::vector<long long> face_part;  // per triangle, when has_parts
};

PlyData parse(std::string_view bytes, const std::string& name) {
  const Header header = parse_header(bytes, name);
  const auto vertex_it =
      std::find_if(header.elements.begin(), header.elements.end(), [](const Element& e) { return e.name == "vertex"; });
  if (vertex_it == header.elements.end()) throw FormatError(name + ": PLY has no vertex element");
  for (const char* axis : {"x", "y", "z"})
    if (std::none_of(vertex_it->properties.begin(), vertex_it->properties.end(),
                     [&](const Property& p) { return p.name == axis && !p.is_list; }))
      throw FormatError(name + ": PLY vertex element has no '" + std::string(axis) + "' property");

  PlyData data;
  BodyReader in(bytes, header.body, header.encoding, name);
  for (const Element& element : header.elements) {
    const bool is_vertex = element.name == "vertex", is_face = element.name == "face";
    const Property* part_property = nullptr;
    if (is_face)
      for (const Property& p : element.properties)
        if (is_part_property(p) && part_property == nullptr) part_property = &p;
    data.has_parts |= part_property != nullptr;
    for (std::size_t i = 0; i < element.count; ++i) {
      const std::string where = element.name + " " + std::to_string(i);
      Vec3 p = Vec3::Zero();
      std::vector<std::uint32_t> corners;
      long long part = 0;
      for (const Property& prop : element.properties) {
        if (!prop.is_list) {
          const double value = in.read(prop.type, where);
          if (is_vertex && prop.name.size() == 1 && prop.name[0] >= 'x' && prop.name[0] <= 'z') p[prop.name[0] - 'x'] = value;
          if (&prop == part_property) part = static_cast<long long>(value);
          continue;
        }
        const double count = in.read(prop.count_type, where);
        if (!(count >= 0) || count > 1e6) throw FormatError(name + ": PLY " + where + ": bad list length");
        for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
          const double value = in.read(prop.type, where);
          if (is_face && is_index_list(prop)) {
            if (!(value >= 0) || value >= static_cast<double>(vertex_it->count) || value != std::floor(value))
              throw FormatError(name + ": PLY " + where + ": vertex index " + std::to_string(value) + " is out of range (" +
                                std::to_string(vertex_it->count) + " vertices)");
            corners.push_back(static_cast<std::uint32_t>(value));
          }
        }
      }
      if (is_vertex) {
        if (!p.allFinite()) throw FormatError(name + ": PLY " + where + " has a non-finite coordinate");
        data.mesh.vertices.push_back(p);
      } else if (is_face) {
        if (corners.size() < 3) throw FormatError(name + ": PLY " + where + " has fewer than 3 vertices");
        for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
          data.mesh.faces.push_back({corners[0], corners[k], corners[k + 1]});
          data.face_part.push_back(part);
        }
      }
    }
  }
  return data;
}

}  // namespace

TriangleMesh parse_ply(std::string_view bytes, std::string_view name) { return parse(bytes, std::string(name)).mesh; }

std::vector<PartMesh> parse_ply_parts(std::string_view bytes, std::string_view name, std::string_view fallback) {
  PlyData data = parse(bytes, std::string(name));
  if (!data.has_parts) return {PartMesh{std::string(fallback), std::string(name), std::move(data.mesh)}};
  std::map<long long, PartMesh> parts;
  std::map<long long, std::map<std::uint32_t, std::uint32_t>> local;
  for (std::size_t f = 0; f < data.mesh.faces.size(); ++f) {
    const long long id = data.face_part[f];
    PartMesh& part = parts[id];
    if (part.name.empty()) {
      part.name = std::to_string(id);
      part.source = std::string(name) + " part " + part.name;
    }
    std::array<std::uint32_t, 3> g{};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = data.mesh.faces[f][k];
      const auto [it, inserted] = local[id].try_emplace(v, static_cast<std::uint32_t>(part.mesh.vertices.size()));
      if (inserted) part.mesh.vertices.push_back(data.mesh.vertices[v]);
      g[k] = it->second;
    }
    part.mesh.faces.push_back(g);
  }
  std::vector<PartMesh> out;
  for (auto& [id, part] : parts) out.push_back(std::move(part));
  if (out.empty()) throw FormatError(std::string(name) + ": PLY has no faces, so no part meshes");
  return out;
}

TriangleMesh read_ply(const std::filesystem::path& path) { return parse_ply(read_file(path), path.string()); }

std::vector<PartMesh> read_ply_parts(const std::filesystem::path& path) {
  return parse_ply_parts(read_file(path), path.string(), path.stem().string());
}

std::string format_ply(const TriangleMesh& mesh) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment topomorph\nelement vertex " +
                    std::to_string(mesh.vertices.size()) +
                    "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                    std::to_string(mesh.faces.size()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
  auto put = [&out](auto value) {
    unsigned char raw[sizeof(value)];
    std::memcpy(raw, &value, sizeof(value));
    if constexpr (std::endian::native == std::endian::big) std::reverse(raw, raw + sizeof(value));
    out.append(reinterpret_cast<const char*>(raw), sizeof(value));
  };
  for (const Vec3& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) put(v[k]);
  for (const auto& f : mesh.faces) {
    put(static_cast<std::uint8_t>(3));
    for (std::uint32_t i : f) put(i);
  }
  return out;
}

void write_ply(const TriangleMesh& mesh, const std::filesystem::path& path) { write_file_atomically(path, format_ply(mesh)); }

}  // namespace topomorph::storage
