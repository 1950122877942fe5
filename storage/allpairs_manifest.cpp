// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the manifest of an all-pairs run.
#include "storage/allpairs_manifest.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "storage/file_util.h"
#include "storage/json_fields.h"
#include "storage/result_schema.h"
#include "storage/run_parameters.h"

namespace topomorph::storage {
using nlohmann::json;

namespace {

class Fnv1a {
 public:
  void feed(std::string_view text) {
    for (char c : text) {
      h_ ^= static_cast<unsigned char>(c);
      h_ *= 0x100000001b3ULL;
    }
    h_ ^= 0xffu;  // separator, so ("ab","c") and ("a","bc") differ
    h_ *= 0x100000001b3ULL;
  }
  [[nodiscard]] std::string hex() const { return fmt::format("{:016x}", h_); }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace

std::string AllPairsManifest::fingerprint() const {
  Fnv1a h;
  h.feed(std::to_string(shapes.size()));
  for (const StoreShape& s : shapes) {
    h.feed(s.name);
    h.feed(s.graph_json);
  }
  return h.hex();
}

std::string AllPairsManifest::run_fingerprint() const {
  Fnv1a h;
  h.feed(fingerprint());
  h.feed(method);
  h.feed(std::to_string(seed));
  h.feed(parameters);
  return h.hex();
}

std::string AllPairsManifest::description() const {
  return fmt::format("{} shapes, method {}, seed {}, fingerprint {}", shapes.size(), method, seed, fingerprint());
}

std::string format_allpairs_manifest(const AllPairsManifest& m) {
  json j;
  j["format"] = schema::kFormatName;
  j["schema_version"] = schema::kVersion;
  j["run_kind"] = schema::kRunAllPairs;
  j["collection_fingerprint"] = m.fingerprint();
  j["run_fingerprint"] = m.run_fingerprint();
  j["method"] = m.method;
  j["seed"] = m.seed;
  j["topomorph_version"] = m.tool_version;
  j[schema::kManifestParameters] = parameter_lines(m.parameters);
  j["shapes"] = json::array();
  for (const StoreShape& s : m.shapes)
    j["shapes"].push_back({{"name", s.name}, {"path", s.source_path}, {"parts", s.part_count}, {"graph", s.graph_json}});
  j["skipped"] = json::array();
  for (const SkippedShape& s : m.skipped) j["skipped"].push_back({{"path", s.path}, {"reason", s.reason}});
  return j.dump(1) + "\n";
}

AllPairsManifest read_allpairs_manifest(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / schema::kManifestFile;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw MissingInput(dir.string() + ": not a topomorph result store (no " + schema::kManifestFile + ")");
  json j;
  try {
    j = json::parse(read_file(path));
  } catch (const json::exception& e) {
    throw StoreError(path.string() + ": unreadable manifest (" + e.what() + ")");
  }
  if (!j.is_object() || member_or<std::string>(j, "format", "") != schema::kFormatName)
    throw StoreError(path.string() + ": not a topomorph result store manifest");
  const int version = member_or<int>(j, "schema_version", 0);
  if (version != schema::kVersion)
    throw StoreError(
        fmt::format("{}: store of schema version {}, this topomorph reads version {} (README \"Result store\": "
                    "rerun allpairs into a new folder)",
                    path.string(), version, schema::kVersion));
  if (member_or<std::string>(j, "run_kind", "") != schema::kRunAllPairs)
    throw StoreError(fmt::format("{}: run kind '{}', expected '{}'", path.string(), member_or<std::string>(j, "run_kind", ""),
                                 schema::kRunAllPairs));
  AllPairsManifest m;
  try {
    m.method = j.at("method").get<std::string>();
    m.seed = j.at("seed").get<std::uint64_t>();
    m.tool_version = member_or<std::string>(j, "topomorph_version", "");
    for (const json& line : j.at(schema::kManifestParameters)) m.parameters += line.get<std::string>() + "\n";
    for (const json& s : j.at("shapes"))
      m.shapes.push_back({s.at("name").get<std::string>(), s.at("path").get<std::string>(), s.at("graph").get<std::string>(),
                          s.at("parts").get<std::uint32_t>()});
    for (const json& s : j.at("skipped"))
      m.skipped.push_back({s.at("path").get<std::string>(), s.at("reason").get<std::string>()});
  } catch (const json::exception& e) {
    throw StoreError(path.string() + ": malformed manifest (" + e.what() + ")");
  }
  // Both fingerprints are derived from the content: an edited method, seed, parameter or graph is
  // caught here rather than trusted.
  if (m.fingerprint() != member_or<std::string>(j, "collection_fingerprint", ""))
    throw StoreError(path.string() + ": manifest fingerprint does not match its shapes (edited or damaged)");
  if (m.run_fingerprint() != member_or<std::string>(j, "run_fingerprint", ""))
    throw StoreError(path.string() + ": run fingerprint does not match its method, seed and parameters (edited or damaged)");
  return m;
}

}  // namespace topomorph::storage
