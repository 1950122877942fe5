// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the provenance sidecar of an in-between graph file.
#include "storage/blend_provenance.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"

namespace topomorph::storage {
namespace {

using nlohmann::ordered_json;

constexpr const char* kFormat = "topomorph-blend-provenance";
constexpr int kVersion = 1;

FormatError field_error(std::string_view name, const std::string& field, const std::string& what) {
  return FormatError(std::string(name) + ": " + field + ": " + what);
}

const ordered_json& member(const ordered_json& doc, const char* key, std::string_view name) {
  const auto it = doc.find(key);
  if (it == doc.end()) throw field_error(name, key, "missing");
  return *it;
}

std::string text_of(const ordered_json& value, const std::string& field, std::string_view name) {
  if (!value.is_string()) throw field_error(name, field, "expected a string");
  const std::string s = value.get<std::string>();
  if (s.empty()) throw field_error(name, field, "is empty");
  return s;
}

}  // namespace

std::filesystem::path provenance_path(const std::filesystem::path& graph_file) {
  std::filesystem::path out = graph_file;
  out += ".blend.json";
  return out;
}

std::string format_blend_provenance(const BlendProvenance& p) {
  ordered_json doc;
  doc["format"] = kFormat;
  doc["version"] = kVersion;
  doc["source"] = p.source.string();
  doc["target"] = p.target.string();
  doc["correspondence"] = p.correspondence ? ordered_json(p.correspondence->string()) : ordered_json(nullptr);
  doc["t"] = p.t;
  doc["parts"] = p.parts;
  return doc.dump(2) + "\n";
}

BlendProvenance parse_blend_provenance(std::string_view text, std::string_view name) {
  ordered_json doc;
  try {
    doc = ordered_json::parse(text);
  } catch (const ordered_json::parse_error& e) {
    throw FormatError(std::string(name) + ": not JSON: " + e.what());
  }
  if (!doc.is_object()) throw FormatError(std::string(name) + ": expected a JSON object");
  const ordered_json& format = member(doc, "format", name);
  if (!format.is_string() || format.get<std::string>() != kFormat)
    throw field_error(name, "format", std::string("expected \"") + kFormat + "\"");
  const ordered_json& version = member(doc, "version", name);
  if (!version.is_number_integer() || version.get<int>() != kVersion)
    throw field_error(name, "version", "expected " + std::to_string(kVersion));
  BlendProvenance p;
  p.source = text_of(member(doc, "source", name), "source", name);
  p.target = text_of(member(doc, "target", name), "target", name);
  const ordered_json& c = member(doc, "correspondence", name);
  if (!c.is_null()) p.correspondence = text_of(c, "correspondence", name);
  const ordered_json& t = member(doc, "t", name);
  if (!t.is_number()) throw field_error(name, "t", "expected a number");
  p.t = t.get<double>();
  if (!std::isfinite(p.t) || p.t < 0.0 || p.t > 1.0) throw field_error(name, "t", "is " + exact_number(p.t) + ", outside [0, 1]");
  const ordered_json& parts = member(doc, "parts", name);
  if (!parts.is_array()) throw field_error(name, "parts", "expected an array of part names");
  for (std::size_t i = 0; i < parts.size(); ++i) p.parts.push_back(text_of(parts[i], "parts[" + std::to_string(i) + "]", name));
  return p;
}

BlendProvenance read_blend_provenance(const std::filesystem::path& path) {
  BlendProvenance p = parse_blend_provenance(read_file(path), path.string());
  const std::filesystem::path dir = path.parent_path();
  auto resolve = [&](std::filesystem::path& f) {
    if (f.is_relative()) f = dir / f;
  };
  resolve(p.source);
  resolve(p.target);
  if (p.correspondence) resolve(*p.correspondence);
  return p;
}

void write_blend_provenance(const BlendProvenance& provenance, const std::filesystem::path& path) {
  write_file_atomically(path, format_blend_provenance(provenance));
}

}  // namespace topomorph::storage
