// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: blend-at provenance sidecars.
#include "storage/blend_provenance.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/json_fields.h"

namespace topomorph::storage {
using nlohmann::json;

std::filesystem::path blend_provenance_path(const std::filesystem::path& graph_file) {
  return std::filesystem::path(graph_file.string() + ".blend.json");
}

std::string format_blend_provenance(const BlendProvenance& p) {
  json j;
  j["format"] = kBlendProvenanceFormat;
  j["version"] = kBlendProvenanceVersion;
  j["source"] = p.source.string();
  j["target"] = p.target.string();
  j["correspondence"] = p.correspondence;
  j["t"] = p.t;
  j["parts"] = p.parts;
  j["graph"] = p.graph.string();
  return j.dump(2) + "\n";
}

BlendProvenance parse_blend_provenance(std::string_view text, std::string_view name) {
  const std::string where(name);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw FormatError(where + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_object() || member_or<std::string>(j, "format", "") != kBlendProvenanceFormat)
    throw FormatError(where + ": not a blend-at provenance file (format must be \"" + kBlendProvenanceFormat + "\")");
  if (member_or<int>(j, "version", 0) != kBlendProvenanceVersion)
    throw FormatError(where + ": version " + std::to_string(member_or<int>(j, "version", 0)) + ", this topomorph reads " +
                      std::to_string(kBlendProvenanceVersion));
  BlendProvenance p;
  const auto string_member = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_string()) throw FormatError(where + ": member '" + key + "' must be a string");
    return j[key].get<std::string>();
  };
  p.source = string_member("source");
  p.target = string_member("target");
  p.correspondence = string_member("correspondence");
  p.graph = string_member("graph");
  if (!j.contains("t") || !j["t"].is_number()) throw FormatError(where + ": member 't' must be a number");
  p.t = j["t"].get<double>();
  if (!(p.t >= 0.0 && p.t <= 1.0)) throw FormatError(where + ": member 't' is outside [0, 1]");
  if (!j.contains("parts") || !j["parts"].is_array()) throw FormatError(where + ": member 'parts' must be an array");
  for (std::size_t i = 0; i < j["parts"].size(); ++i) {
    if (!j["parts"][i].is_string()) throw FormatError(where + ": parts[" + std::to_string(i) + "] must be a string");
    p.parts.push_back(j["parts"][i].get<std::string>());
  }
  return p;
}

void write_blend_provenance(const BlendProvenance& p) {
  write_file_atomically(blend_provenance_path(p.graph), format_blend_provenance(p));
}

BlendProvenance read_blend_provenance(const std::filesystem::path& graph_file) {
  const std::filesystem::path path = blend_provenance_path(graph_file);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MissingInput(path.string() + ": no blend-at provenance file");
  return parse_blend_provenance(read_file(path), path.string());
}

}  // namespace topomorph::storage
