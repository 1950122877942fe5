// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the bytes of an in-between graph, and the native JSON text written straight from a graph.
#include "storage/blend_graph_codec.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/common/byte_codec.h"
#include "core/common/errors.h"
#include "storage/native_graph.h"

namespace topomorph::storage {
namespace {

constexpr std::size_t kPointBytes = 3 * 8;
constexpr std::size_t kCoordBytes = 2 * 8;
constexpr std::size_t kPartBytes = 8 + 1 + 8 + 8 + 8;  // name, kind, a count, mesh path (no point)
constexpr std::size_t kContactBytes = 8 + 1 + 4 + 4 + 8 + 8;
constexpr std::size_t kGroupBytes = 8 + 1 + 12 * 8 + 4;

constexpr SymmetryKind kSymmetryKinds[] = {SymmetryKind::Reflection, SymmetryKind::Rotation, SymmetryKind::Translation,
                                           SymmetryKind::Unknown};

std::uint8_t symmetry_code(SymmetryKind kind) {
  for (std::uint8_t i = 0; i < std::size(kSymmetryKinds); ++i)
    if (kSymmetryKinds[i] == kind) return i;
  throw InvalidInput("blend graph: unknown symmetry kind");
}

void put_vec3(ByteWriter& w, const Vec3& v) {
  w.put(v.x());
  w.put(v.y());
  w.put(v.z());
}

void put_coords(ByteWriter& w, const std::vector<PartCoord>& coords) {
  w.put<std::uint64_t>(coords.size());
  for (const PartCoord& uv : coords) {
    w.put(uv.u);
    w.put(uv.v);
  }
}

/// Reads an encoded graph, every error naming the graph.
class GraphReader {
 public:
  GraphReader(std::string_view bytes, std::string_view name) : name_(name), rd_(bytes, name_.c_str()) {}

  [[nodiscard]] FormatError error(const std::string& what) const { return FormatError(name_ + ": " + what); }

  StructureGraph read() {
    codec();
    StructureGraph g;
    g.name = rd_.get_bytes();
    const std::uint64_t parts = rd_.get_count(kPartBytes);
    for (std::uint64_t i = 0; i < parts; ++i) g.parts.push_back(part(i));
    const std::uint64_t contacts = rd_.get_count(kContactBytes);
    for (std::uint64_t i = 0; i < contacts; ++i) g.contacts.push_back(contact(g, i));
    const std::uint64_t groups = rd_.get_count(kGroupBytes);
    for (std::uint64_t i = 0; i < groups; ++i) g.groups.push_back(group(g, i));
    rd_.expect_done();
    return g;
  }

  /// read()'s checks without building the graph (no allocation beyond names).
  void check() {
    codec();
    (void)rd_.get_bytes();
    const std::uint64_t parts = rd_.get_count(kPartBytes);
    for (std::uint64_t i = 0; i < parts; ++i) {
      (void)rd_.get_bytes();
      const auto kind = rd_.get<std::uint8_t>();
      if (kind > 1) throw error("parts[" + std::to_string(i) + "]: unknown part kind " + std::to_string(kind));
      std::uint64_t n = control_count(i, kind == 0 ? "control" : "u control");
      if (kind == 1) {
        const std::uint64_t nv = control_count(i, "v control");
        if (nv > std::numeric_limits<std::uint64_t>::max() / n)
          throw error("parts[" + std::to_string(i) + "]: control grid overflows");
        n *= nv;
      }
      skip_doubles(n, 3);
      (void)rd_.get_bytes();
    }
    const std::uint64_t contacts = rd_.get_count(kContactBytes);
    for (std::uint64_t i = 0; i < contacts; ++i) {
      const std::string where = "contacts[" + std::to_string(i) + "]";
      (void)rd_.get_bytes();
      if (const auto kind = rd_.get<std::uint8_t>(); kind > 1)
        throw error(where + ": unknown contact kind " + std::to_string(kind));
      (void)part_id(parts, where + ".parts[0]");
      (void)part_id(parts, where + ".parts[1]");
      for (const char* side : {".coords[0]", ".coords[1]"}) {
        const std::uint64_t n = rd_.get_count(kCoordBytes);
        if (n == 0) throw error(where + side + ": no coordinates");
        skip_doubles(n, 2);
      }
    }
    const std::uint64_t groups = rd_.get_count(kGroupBytes);
    for (std::uint64_t i = 0; i < groups; ++i) {
      const std::string where = "groups[" + std::to_string(i) + "]";
      const std::uint64_t members = rd_.get_count(4);
      for (std::uint64_t k = 0; k < members; ++k) (void)part_id(parts, where + ".members[" + std::to_string(k) + "]");
      if (const auto kind = rd_.get<std::uint8_t>(); kind >= std::size(kSymmetryKinds))
        throw error(where + ": unknown symmetry kind " + std::to_string(kind));
      skip_doubles(3, 3);
      (void)rd_.get<std::int32_t>();
      skip_doubles(1, 3);
    }
    rd_.expect_done();
  }

 private:
  void codec() {
    const auto codec = rd_.get<std::uint8_t>();
    if (codec != kBlendGraphCodec)
      throw error("graph codec " + std::to_string(codec) + ", this topomorph reads " + std::to_string(kBlendGraphCodec));
  }
  /// Skips `n` items of `width` doubles.
  void skip_doubles(std::uint64_t n, std::uint64_t width) {
    for (std::uint64_t k = 0; k < n * width; ++k) (void)rd_.get<double>();
  }
  Vec3 vec3() {
    const double x = rd_.get<double>(), y = rd_.get<double>(), z = rd_.get<double>();
    return {x, y, z};
  }
  std::vector<Vec3> points(std::uint64_t n) {
    std::vector<Vec3> pts;
    pts.reserve(n);
    for (std::uint64_t k = 0; k < n; ++k) pts.push_back(vec3());
    return pts;
  }
  /// A control count ≥ 1.
  std::uint64_t control_count(std::uint64_t part, const char* which) {
    const std::uint64_t n = rd_.get_count(kPointBytes);
    if (n == 0) throw error("parts[" + std::to_string(part) + "]: " + which + " count is 0");
    return n;
  }
  Part part(std::uint64_t i) {
    Part p;
    p.name = rd_.get_bytes();
    const auto kind = rd_.get<std::uint8_t>();
    if (kind == 0) {
      p.geometry = BSplineCurve(points(control_count(i, "control")));
    } else if (kind == 1) {
      const std::uint64_t nu = control_count(i, "u control"), nv = control_count(i, "v control");
      if (nv > std::numeric_limits<std::uint64_t>::max() / nu)
        throw error("parts[" + std::to_string(i) + "]: control grid overflows");
      // The points themselves are counted against the bytes left by the reads.
      p.geometry = BSplineSheet(nu, nv, points(nu * nv));
    } else {
      throw error("parts[" + std::to_string(i) + "]: unknown part kind " + std::to_string(kind));
    }
    p.mesh_path = rd_.get_bytes();
    return p;
  }
  PartId part_id(std::size_t parts, const std::string& where) {
    const auto id = rd_.get<std::uint32_t>();
    if (id >= parts)
      throw error(where + ": part id " + std::to_string(id) + " out of range (" + std::to_string(parts) + " parts)");
    return PartId(id);
  }
  std::vector<PartCoord> coords(const std::string& where) {
    std::vector<PartCoord> out(rd_.get_count(kCoordBytes));
    if (out.empty()) throw error(where + ": no coordinates");
    for (PartCoord& uv : out) {
      uv.u = rd_.get<double>();
      uv.v = rd_.get<double>();
    }
    return out;
  }
  Contact contact(const StructureGraph& g, std::uint64_t i) {
    const std::string where = "contacts[" + std::to_string(i) + "]";
    Contact c;
    c.name = rd_.get_bytes();
    const auto kind = rd_.get<std::uint8_t>();
    if (kind > 1) throw error(where + ": unknown contact kind " + std::to_string(kind));
    c.kind = kind == 0 ? ContactKind::Point : ContactKind::Line;
    c.a = part_id(g.parts.size(), where + ".parts[0]");
    c.b = part_id(g.parts.size(), where + ".parts[1]");
    c.coords_a = coords(where + ".coords[0]");
    c.coords_b = coords(where + ".coords[1]");
    return c;
  }
  SymmetryGroup group(const StructureGraph& g, std::uint64_t i) {
    const std::string where = "groups[" + std::to_string(i) + "]";
    SymmetryGroup s;
    s.members.resize(rd_.get_count(4));
    for (std::size_t k = 0; k < s.members.size(); ++k)
      s.members[k] = part_id(g.parts.size(), where + ".members[" + std::to_string(k) + "]");
    const auto kind = rd_.get<std::uint8_t>();
    if (kind >= std::size(kSymmetryKinds)) throw error(where + ": unknown symmetry kind " + std::to_string(kind));
    s.kind = kSymmetryKinds[kind];
    s.generator.point = vec3();
    s.generator.normal = vec3();
    s.generator.axis = vec3();
    s.generator.order = rd_.get<std::int32_t>();
    s.generator.translation = vec3();
    return s;
  }

  std::string name_;
  ByteReader rd_;
};

/// The pretty printing of nlohmann::json::dump(1, '\t') — one tab per level, "key": value, empty
/// arrays as [] — for the fixed shape of a native graph document (object keys in sorted order, as
/// the document's std::map keeps them). Numbers go through the same shortest-round-trip
/// conversion the document uses (nlohmann::detail::to_chars), non-finite ones as null.
class Pretty {
 public:
  explicit Pretty(std::string& out) : out_(out) {}

  void indent(int depth) { out_.append(static_cast<std::size_t>(depth), '\t'); }
  /// `n` elements, element(i, depth) writing element i at `depth + 1`; the array itself at `depth`.
  template <typename Element>
  void array(std::size_t n, int depth, Element&& element) {
    if (n == 0) {
      out_ += "[]";
      return;
    }
    out_ += "[\n";
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) out_ += ",\n";
      indent(depth + 1);
      element(i, depth + 1);
    }
    out_ += '\n';
    indent(depth);
    out_ += ']';
  }
  void open_object() { out_ += "{\n"; }
  /// The member `key` of an object at `depth` (`first`: no comma before it).
  void key(int depth, std::string_view k, bool first = false) {
    if (!first) out_ += ",\n";
    indent(depth + 1);
    out_ += '"';
    out_ += k;
    out_ += "\": ";
  }
  void close_object(int depth) {
    out_ += '\n';
    indent(depth);
    out_ += '}';
  }
  void number(double x) {
    if (!std::isfinite(x)) {
      out_ += "null";
      return;
    }
    char buffer[64];
    const char* end = nlohmann::detail::to_chars(buffer, buffer + sizeof buffer, x);
    out_.append(buffer, static_cast<std::size_t>(end - buffer));
  }
  template <typename Integer>
  void integer(Integer x) {
    char buffer[24];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
    out_.append(buffer, static_cast<std::size_t>(end - buffer));
  }
  /// A string as the document escapes it (strict UTF-8, like format_native_graph): printable
  /// ASCII without quotes or backslashes as it is, anything else through nlohmann's escaping.
  void string(const std::string& s) {
    for (const char ch : s) {
      const auto c = static_cast<unsigned char>(ch);
      if (c < 0x20 || c >= 0x7f || c == '"' || c == '\\') {
        out_ += nlohmann::json(s).dump();
        return;
      }
    }
    out_ += '"';
    out_ += s;
    out_ += '"';
  }
  /// A constant known to need no escaping.
  void plain(const char* s) {
    out_ += '"';
    out_ += s;
    out_ += '"';
  }
  void vec3(const Vec3& v, int depth) {
    array(3, depth, [&](std::size_t i, int) { number(v[static_cast<Eigen::Index>(i)]); });
  }

 private:
  std::string& out_;
};

}  // namespace

std::string encode_blend_graph(const StructureGraph& g) {
  ByteWriter w;
  w.put(kBlendGraphCodec);
  w.put_bytes(g.name);
  w.put<std::uint64_t>(g.parts.size());
  for (const Part& p : g.parts) {
    w.put_bytes(p.name);
    if (p.is_curve()) {
      w.put<std::uint8_t>(0);
      w.put<std::uint64_t>(p.control_count());
    } else {
      w.put<std::uint8_t>(1);
      w.put<std::uint64_t>(p.sheet().count_u());
      w.put<std::uint64_t>(p.sheet().count_v());
    }
    for (const Vec3& c : p.controls()) put_vec3(w, c);
    w.put_bytes(p.mesh_path);
  }
  w.put<std::uint64_t>(g.contacts.size());
  for (const Contact& c : g.contacts) {
    w.put_bytes(c.name);
    w.put<std::uint8_t>(c.kind == ContactKind::Point ? 0 : 1);
    w.put(c.a.value);
    w.put(c.b.value);
    put_coords(w, c.coords_a);
    put_coords(w, c.coords_b);
  }
  w.put<std::uint64_t>(g.groups.size());
  for (const SymmetryGroup& s : g.groups) {
    w.put<std::uint64_t>(s.members.size());
    for (PartId m : s.members) w.put(m.value);
    w.put(symmetry_code(s.kind));
    put_vec3(w, s.generator.point);
    put_vec3(w, s.generator.normal);
    put_vec3(w, s.generator.axis);
    w.put<std::int32_t>(s.generator.order);
    put_vec3(w, s.generator.translation);
  }
  return w.take();
}

StructureGraph decode_blend_graph(std::string_view bytes, std::string_view name) { return GraphReader(bytes, name).read(); }

void check_blend_graph(std::string_view bytes, std::string_view name) { GraphReader(bytes, name).check(); }

std::string native_graph_json(const StructureGraph& g) {
  std::string out;
  std::size_t numbers = 0;
  for (const Part& p : g.parts) numbers += 3 * p.control_count();
  out.reserve(28 * numbers + 4096);  // ~28 bytes per control coordinate (indent, digits, comma)
  Pretty j(out);
  j.open_object();
  j.key(0, "contacts", true);
  j.array(g.contacts.size(), 1, [&](std::size_t i, int d) {
    const Contact& c = g.contacts.raw()[i];
    j.open_object();
    j.key(d, "coords", true);
    j.array(2, d + 1, [&](std::size_t side, int ds) {
      const std::vector<PartCoord>& list = side == 0 ? c.coords_a : c.coords_b;
      j.array(list.size(), ds, [&](std::size_t k, int dk) {
        j.array(2, dk, [&](std::size_t e, int) { j.number(e == 0 ? list[k].u : list[k].v); });
      });
    });
    j.key(d, "id");
    j.string(c.name);
    j.key(d, "kind");
    j.plain(to_string(c.kind));
    j.key(d, "parts");
    j.array(2, d + 1, [&](std::size_t e, int) { j.string(g.parts[e == 0 ? c.a : c.b].name); });
    j.close_object(d);
  });
  j.key(0, "format");
  j.plain("topomorph-graph");
  j.key(0, "groups");
  j.array(g.groups.size(), 1, [&](std::size_t i, int d) {
    const SymmetryGroup& s = g.groups.raw()[i];
    j.open_object();
    j.key(d, "generator", true);
    j.open_object();
    const int dg = d + 1;
    j.key(dg, "axis", true);
    j.vec3(s.generator.axis, dg + 1);
    j.key(dg, "normal");
    j.vec3(s.generator.normal, dg + 1);
    j.key(dg, "order");
    j.integer(s.generator.order);
    j.key(dg, "point");
    j.vec3(s.generator.point, dg + 1);
    j.key(dg, "translation");
    j.vec3(s.generator.translation, dg + 1);
    j.close_object(dg);
    j.key(d, "kind");
    j.plain(to_string(s.kind));
    j.key(d, "members");
    j.array(s.members.size(), d + 1, [&](std::size_t k, int) { j.string(g.parts[s.members[k]].name); });
    j.close_object(d);
  });
  j.key(0, "name");
  j.string(g.name);
  j.key(0, "parts");
  j.array(g.parts.size(), 1, [&](std::size_t i, int d) {
    const Part& p = g.parts.raw()[i];
    j.open_object();
    j.key(d, "controls", true);
    if (p.is_curve())
      j.array(1, d + 1, [&](std::size_t, int) { j.integer(p.control_count()); });
    else
      j.array(2, d + 1, [&](std::size_t e, int) { j.integer(e == 0 ? p.sheet().count_u() : p.sheet().count_v()); });
    j.key(d, "id");
    j.string(p.name);
    j.key(d, "kind");
    j.plain(to_string(p.kind()));
    if (!p.mesh_path.empty()) {
      j.key(d, "mesh");
      j.string(p.mesh_path);
    }
    j.key(d, "points");
    const std::vector<Vec3>& pts = p.controls();
    j.array(pts.size(), d + 1, [&](std::size_t k, int dk) { j.vec3(pts[k], dk); });
    j.close_object(d);
  });
  j.key(0, "version");
  j.integer(kNativeGraphVersion);
  j.close_object(0);
  out += '\n';
  return out;
}

std::string blend_graph_json(std::string_view bytes, std::string_view name) {
  return native_graph_json(decode_blend_graph(bytes, name));
}

}  // namespace topomorph::storage
