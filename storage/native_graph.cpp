// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the native graph format (JSON).
#include "storage/native_graph.h"

#include <nlohmann/json.hpp>
#include <optional>

#include "core/common/errors.h"

namespace topomorph::storage {
namespace {

using nlohmann::json;

class Reader {
 public:
  explicit Reader(std::string_view name) : name_(name) {}

  [[nodiscard]] FormatError error(const std::string& path, const std::string& what) const {
    return FormatError(name_ + ": " + path + ": " + what);
  }
  const json& field(const json& object, const std::string& path, const char* key) const {
    if (!object.is_object()) throw error(path, "expected an object");
    const auto it = object.find(key);
    if (it == object.end()) throw error(path, std::string("missing field '") + key + "'");
    return *it;
  }
  double number(const json& value, const std::string& path) const {
    if (!value.is_number()) throw error(path, "expected a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) throw error(path, "is not finite");
    return x;
  }
  std::string string(const json& value, const std::string& path) const {
    if (!value.is_string()) throw error(path, "expected a string");
    return value.get<std::string>();
  }
  std::size_t count(const json& value, const std::string& path) const {
    if (!value.is_number_unsigned() || value.get<std::uint64_t>() == 0 || value.get<std::uint64_t>() > 1'000'000)
      throw error(path, "expected a positive integer");
    return value.get<std::size_t>();
  }
  const json& array(const json& value, const std::string& path) const {
    if (!value.is_array()) throw error(path, "expected an array");
    return value;
  }
  Vec3 vec3(const json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 3) throw error(path, "expected [x, y, z]");
    return {number(value[0], path + "[0]"), number(value[1], path + "[1]"), number(value[2], path + "[2]")};
  }
  /// The part a string names, or nullopt (recorded in `unknown`) when the graph has none of it.
  std::optional<PartId> part(const StructureGraph& g, const json& value, const std::string& path,
                             std::vector<ValidationIssue>& unknown) const {
    const std::string n = string(value, path);
    const auto id = g.find_part(n);
    if (!id) unknown.push_back({name_ + ": " + path, "names unknown part '" + n + "'"});
    return id;
  }

 private:
  std::string name_;
};

json vec3_json(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

SymmetryKind kind_from(const Reader& r, const std::string& text, const std::string& path) {
  for (SymmetryKind k : {SymmetryKind::Reflection, SymmetryKind::Rotation, SymmetryKind::Translation, SymmetryKind::Unknown})
    if (text == to_string(k)) return k;
  throw r.error(path, "unknown symmetry kind '" + text + "'");
}

}  // namespace

StructureGraph parse_native_graph(std::string_view text, std::string_view name, std::vector<ValidationIssue>* references) {
  const Reader r(name);
  std::vector<ValidationIssue> unknown;
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {  // parse_error, and out_of_range for overflowing numbers
    throw FormatError(std::string(name) + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_object()) throw r.error("$", "expected a JSON object");
  if (r.string(r.field(doc, "$", "format"), "format") != "topomorph-graph") throw r.error("format", "is not 'topomorph-graph'");
  const json& version = r.field(doc, "$", "version");
  if (!version.is_number_integer() || version.get<int>() != kNativeGraphVersion)
    throw r.error("version", "unsupported version (this build reads " + std::to_string(kNativeGraphVersion) + ")");

  StructureGraph g;
  if (doc.contains("name")) g.name = r.string(doc["name"], "name");
  const json& parts = r.array(r.field(doc, "$", "parts"), "parts");
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string path = "parts[" + std::to_string(i) + "]";
    const json& jp = parts[i];
    Part p;
    p.name = r.string(r.field(jp, path, "id"), path + ".id");
    if (p.name.empty()) throw r.error(path + ".id", "is empty");
    if (g.find_part(p.name)) throw r.error(path + ".id", "duplicates part '" + p.name + "'");
    const std::string kind = r.string(r.field(jp, path, "kind"), path + ".kind");
    const json& counts = r.array(r.field(jp, path, "controls"), path + ".controls");
    const json& points = r.array(r.field(jp, path, "points"), path + ".points");
    std::vector<Vec3> pts;
    for (std::size_t k = 0; k < points.size(); ++k) pts.push_back(r.vec3(points[k], path + ".points[" + std::to_string(k) + "]"));
    if (kind == "curve") {
      if (counts.size() != 1) throw r.error(path + ".controls", "a curve has one count");
      if (r.count(counts[0], path + ".controls[0]") != pts.size()) throw r.error(path + ".points", "count differs from controls");
      p.geometry = BSplineCurve(std::move(pts));
    } else if (kind == "sheet") {
      if (counts.size() != 2) throw r.error(path + ".controls", "a sheet has two counts");
      const std::size_t nu = r.count(counts[0], path + ".controls[0]"), nv = r.count(counts[1], path + ".controls[1]");
      if (nu * nv != pts.size()) throw r.error(path + ".points", "count differs from controls");
      p.geometry = BSplineSheet(nu, nv, std::move(pts));
    } else {
      throw r.error(path + ".kind", "is neither 'curve' nor 'sheet'");
    }
    if (jp.contains("mesh")) p.mesh_path = r.string(jp["mesh"], path + ".mesh");
    g.parts.push_back(std::move(p));
  }

  if (doc.contains("contacts")) {
    const json& contacts = r.array(doc["contacts"], "contacts");
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const std::string path = "contacts[" + std::to_string(i) + "]";
      const json& jc = contacts[i];
      Contact c;
      if (jc.contains("id")) c.name = r.string(jc["id"], path + ".id");
      const json& ends = r.array(r.field(jc, path, "parts"), path + ".parts");
      if (ends.size() != 2) throw r.error(path + ".parts", "expected two part ids");
      const auto a = r.part(g, ends[0], path + ".parts[0]", unknown);
      const auto b = r.part(g, ends[1], path + ".parts[1]", unknown);
      if (a && b) {
        c.a = *a;
        c.b = *b;
      }
      const std::string kind = jc.contains("kind") ? r.string(jc["kind"], path + ".kind") : "point";
      if (kind != "point" && kind != "line") throw r.error(path + ".kind", "is neither 'point' nor 'line'");
      c.kind = kind == "point" ? ContactKind::Point : ContactKind::Line;
      const json& coords = r.array(r.field(jc, path, "coords"), path + ".coords");
      if (coords.size() != 2) throw r.error(path + ".coords", "expected one coordinate list per part");
      for (int side = 0; side < 2; ++side) {
        const std::string cpath = path + ".coords[" + std::to_string(side) + "]";
        auto& out = side == 0 ? c.coords_a : c.coords_b;
        for (std::size_t k = 0; k < r.array(coords[static_cast<std::size_t>(side)], cpath).size(); ++k) {
          const json& uv = coords[static_cast<std::size_t>(side)][k];
          const std::string upath = cpath + "[" + std::to_string(k) + "]";
          if (!uv.is_array() || uv.size() != 2) throw r.error(upath, "expected [u, v]");
          out.push_back({r.number(uv[0], upath + "[0]"), r.number(uv[1], upath + "[1]")});
        }
        if (out.empty()) throw r.error(cpath, "is empty");
      }
      if (a && b) g.contacts.push_back(std::move(c));  // else left out: each unknown end is reported
    }
  }

  if (doc.contains("groups")) {
    const json& groups = r.array(doc["groups"], "groups");
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const std::string path = "groups[" + std::to_string(i) + "]";
      const json& jg = groups[i];
      SymmetryGroup s;
      const json& members = r.array(r.field(jg, path, "members"), path + ".members");
      bool resolved = true;
      for (std::size_t k = 0; k < members.size(); ++k) {
        if (const auto id = r.part(g, members[k], path + ".members[" + std::to_string(k) + "]", unknown))
          s.members.push_back(*id);
        else
          resolved = false;
      }
      if (jg.contains("kind")) {
        s.kind = kind_from(r, r.string(jg["kind"], path + ".kind"), path + ".kind");
        const json& gen = r.field(jg, path, "generator");
        const std::string gpath = path + ".generator";
        s.generator.point = r.vec3(r.field(gen, gpath, "point"), gpath + ".point");
        s.generator.normal = r.vec3(r.field(gen, gpath, "normal"), gpath + ".normal");
        s.generator.axis = r.vec3(r.field(gen, gpath, "axis"), gpath + ".axis");
        s.generator.translation = r.vec3(r.field(gen, gpath, "translation"), gpath + ".translation");
        const json& order = r.field(gen, gpath, "order");
        // Range-checked before the conversion to int; validate() judges the value itself.
        if (!order.is_number_integer() || order.get<std::int64_t>() < -1'000'000 || order.get<std::int64_t>() > 1'000'000)
          throw r.error(gpath + ".order", "expected an integer (a member count)");
        s.generator.order = static_cast<int>(order.get<std::int64_t>());
      } else if (resolved) {
        s = detect_symmetry(g, s.members);
      }
      g.groups.push_back(std::move(s));
    }
  }
  if (!unknown.empty()) {
    if (references != nullptr) {
      references->insert(references->end(), unknown.begin(), unknown.end());
    } else {
      std::string message = std::string(name) + ": " + std::to_string(unknown.size()) + " reference(s) to unknown parts:";
      for (const auto& u : unknown) message += "\n  " + u.text();
      throw FormatError(message);
    }
  }
  return g;
}

std::string format_native_graph(const StructureGraph& g) {
  json doc;
  doc["format"] = "topomorph-graph";
  doc["version"] = kNativeGraphVersion;
  doc["name"] = g.name;
  json parts = json::array();
  for (const Part& p : g.parts) {
    json jp;
    jp["id"] = p.name;
    jp["kind"] = to_string(p.kind());
    jp["controls"] = p.is_curve() ? json::array({p.control_count()}) : json::array({p.sheet().count_u(), p.sheet().count_v()});
    json pts = json::array();
    for (const Vec3& c : p.controls()) pts.push_back(vec3_json(c));
    jp["points"] = std::move(pts);
    if (!p.mesh_path.empty()) jp["mesh"] = p.mesh_path;
    parts.push_back(std::move(jp));
  }
  doc["parts"] = std::move(parts);
  json contacts = json::array();
  for (const Contact& c : g.contacts) {
    json jc;
    jc["id"] = c.name;
    jc["kind"] = to_string(c.kind);
    jc["parts"] = json::array({g.parts[c.a].name, g.parts[c.b].name});
    json coords = json::array();
    for (const auto* side : {&c.coords_a, &c.coords_b}) {
      json list = json::array();
      for (const PartCoord& uv : *side) list.push_back(json::array({uv.u, uv.v}));
      coords.push_back(std::move(list));
    }
    jc["coords"] = std::move(coords);
    contacts.push_back(std::move(jc));
  }
  doc["contacts"] = std::move(contacts);
  json groups = json::array();
  for (const SymmetryGroup& s : g.groups) {
    json jg;
    json members = json::array();
    for (PartId m : s.members) members.push_back(g.parts[m].name);
    jg["members"] = std::move(members);
    jg["kind"] = to_string(s.kind);
    jg["generator"] = {{"point", vec3_json(s.generator.point)},
                       {"normal", vec3_json(s.generator.normal)},
                       {"axis", vec3_json(s.generator.axis)},
                       {"order", s.generator.order},
                       {"translation", vec3_json(s.generator.translation)}};
    groups.push_back(std::move(jg));
  }
  doc["groups"] = std::move(groups);
  return doc.dump(1, '\t') + "\n";
}

}  // namespace topomorph::storage
