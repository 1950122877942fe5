// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the manifest of an analysis run.
#include "storage/analysis_manifest.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "storage/json_fields.h"
#include "storage/result_schema.h"
#include "storage/run_parameters.h"

namespace topomorph::storage {
using nlohmann::json;

bool AnalysisManifest::has(std::string_view analysis) const {
  return std::find(analyses.begin(), analyses.end(), analysis) != analyses.end();
}

std::string format_analysis_manifest(const AnalysisManifest& m) {
  json j;
  j["format"] = schema::kAnalysisFormatName;
  j["schema_version"] = schema::kAnalysisVersion;
  j["run_kind"] = schema::kRunAnalysis;
  j[schema::kAnalysisList] = m.analyses;
  j["distance"] = m.distance;
  j[schema::kAnalysisParameters] = parameter_lines(m.parameters);
  j["source"] = {{"collection_fingerprint", m.collection_fingerprint},
                 {"allpairs_run_fingerprint", m.allpairs_run_fingerprint},
                 {"method", m.method},
                 {"seed", m.seed},
                 {"shape_count", m.shape_count},
                 {"pair_total", m.pair_total},
                 {"pairs", m.source_pairs},
                 {"results_hash", m.source_results_hash}};
  j["categories"] = m.category_source;
  j["part_labels"] = m.has_part_labels;
  j["topomorph_version"] = m.tool_version;
  return j.dump(1) + "\n";
}

AnalysisManifest parse_analysis_manifest(std::string_view text, const std::string& where) {
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    throw StoreError(where + ": unreadable analysis manifest (" + e.what() + ")");
  }
  if (!j.is_object() || member_or<std::string>(j, "format", "") != schema::kAnalysisFormatName)
    throw StoreError(where + ": not a topomorph analysis manifest");
  if (member_or<int>(j, "schema_version", 0) != schema::kAnalysisVersion)
    throw StoreError(fmt::format("{}: analysis of schema version {}, this topomorph reads version {} (rerun `topomorph analyze`)",
                                 where, member_or<int>(j, "schema_version", 0), schema::kAnalysisVersion));
  AnalysisManifest m;
  try {
    m.analyses = j.at(schema::kAnalysisList).get<std::vector<std::string>>();
    m.distance = j.at("distance").get<std::string>();
    for (const json& line : j.at(schema::kAnalysisParameters)) m.parameters += line.get<std::string>() + "\n";
    const json& s = j.at("source");
    m.collection_fingerprint = s.at("collection_fingerprint").get<std::string>();
    m.allpairs_run_fingerprint = s.at("allpairs_run_fingerprint").get<std::string>();
    m.method = s.at("method").get<std::string>();
    m.seed = s.at("seed").get<std::uint64_t>();
    m.shape_count = s.at("shape_count").get<std::uint32_t>();
    m.pair_total = s.at("pair_total").get<std::uint64_t>();
    m.source_pairs = s.at("pairs").get<std::uint64_t>();
    m.source_results_hash = s.at("results_hash").get<std::string>();
    m.category_source = j.at("categories").get<std::string>();
    m.has_part_labels = j.at("part_labels").get<bool>();
    m.tool_version = member_or<std::string>(j, "topomorph_version", "");
  } catch (const json::exception& e) {
    throw StoreError(where + ": malformed analysis manifest (" + e.what() + ")");
  }
  return m;
}

}  // namespace topomorph::storage
