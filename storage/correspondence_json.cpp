// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a predicted correspondence as JSON.
#include "storage/correspondence_json.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"

namespace topomorph::storage {
namespace {

using nlohmann::ordered_json;

constexpr const char* kContract[] = {"source",           "target",           "method",  "energy", "pairs",
                                     "unmatched_source", "unmatched_target", "seconds", "error"};

bool is_contract_member(std::string_view key) {
  return std::find(std::begin(kContract), std::end(kContract), key) != std::end(kContract);
}

class Reader {
 public:
  explicit Reader(std::string_view name) : name_(name) {}
  [[nodiscard]] FormatError error(const std::string& path, const std::string& what) const {
    return FormatError(name_ + ": " + path + ": " + what);
  }
  const ordered_json& field(const ordered_json& doc, const char* key) const {
    const auto it = doc.find(key);
    if (it == doc.end()) throw error(key, "missing");
    return *it;
  }
  std::string string(const ordered_json& value, const std::string& path) const {
    if (!value.is_string()) throw error(path, "expected a string");
    return value.get<std::string>();
  }
  double number(const ordered_json& value, const std::string& path) const {
    if (!value.is_number()) throw error(path, "expected a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) throw error(path, "is not finite");
    return x;
  }
  std::vector<std::string> strings(const ordered_json& value, const std::string& path) const {
    if (!value.is_array()) throw error(path, "expected an array of part ids");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < value.size(); ++i) out.push_back(string(value[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }

 private:
  std::string name_;
};

/// [a, b, c] on one line (scalar elements only).
std::string inline_array(const ordered_json& array) {
  std::string out = "[";
  for (std::size_t i = 0; i < array.size(); ++i) out += (i == 0 ? "" : ", ") + array[i].dump();
  return out + "]";
}

}  // namespace

std::string format_correspondence_json(const CorrespondenceDocument& d) {
  ordered_json doc;
  doc["source"] = d.source;
  doc["target"] = d.target;
  doc["method"] = d.method;
  if (d.error) {
    doc["error"] = *d.error;
  } else {
    doc["energy"] = d.energy;  // NaN is written as null; parse rejects it
    doc["pairs"] = ordered_json::array();
    for (const auto& [s, t] : d.pairs) doc["pairs"].push_back(ordered_json::array({s, t}));
    doc["unmatched_source"] = d.unmatched_source;
    doc["unmatched_target"] = d.unmatched_target;
  }
  doc["seconds"] = d.seconds;
  for (const auto& [key, text] : d.extra) {
    TOPOMORPH_CHECK(!is_contract_member(key) && !doc.contains(key),
                    "correspondence document: extra member '" + key + "' repeats a member");
    try {
      doc[key] = ordered_json::parse(text);
    } catch (const ordered_json::exception&) {
      TOPOMORPH_CHECK(false, "correspondence document: extra member '" + key + "' is not valid JSON");
    }
  }
  // Written member by member, so each pair and each list of part ids stays on one line.
  std::string out = "{";
  bool first = true;
  for (const auto& [key, value] : doc.items()) {
    out += first ? "\n  " : ",\n  ";
    first = false;
    out += ordered_json(key).dump() + ": ";
    if (key == "pairs" && !value.empty()) {
      out += "[";
      for (std::size_t i = 0; i < value.size(); ++i) out += (i == 0 ? "\n    " : ",\n    ") + inline_array(value[i]);
      out += "\n  ]";
    } else if (value.is_array() &&
               std::none_of(value.begin(), value.end(), [](const ordered_json& v) { return v.is_structured(); })) {
      out += inline_array(value);
    } else {
      std::string text = value.dump(2);
      for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 3)) text.replace(at, 1, "\n  ");
      out += text;
    }
  }
  return out + "\n}\n";
}

CorrespondenceDocument parse_correspondence_json(std::string_view text, std::string_view name) {
  const Reader r(name);
  ordered_json doc;
  try {
    doc = ordered_json::parse(text.begin(), text.end());
  } catch (const ordered_json::exception& e) {
    throw FormatError(std::string(name) + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_object()) throw r.error("$", "expected a JSON object");
  CorrespondenceDocument d;
  d.source = r.string(r.field(doc, "source"), "source");
  d.target = r.string(r.field(doc, "target"), "target");
  d.method = r.string(r.field(doc, "method"), "method");
  if (doc.contains("seconds")) d.seconds = r.number(doc["seconds"], "seconds");
  if (doc.contains("error")) {
    d.error = r.string(doc["error"], "error");
  } else {
    d.energy = r.number(r.field(doc, "energy"), "energy");
    const ordered_json& pairs = r.field(doc, "pairs");
    if (!pairs.is_array()) throw r.error("pairs", "expected an array of [source part, target part]");
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const std::string path = "pairs[" + std::to_string(i) + "]";
      if (!pairs[i].is_array() || pairs[i].size() != 2) throw r.error(path, "expected [source part, target part]");
      d.pairs.emplace_back(r.string(pairs[i][0], path + "[0]"), r.string(pairs[i][1], path + "[1]"));
    }
    d.unmatched_source = r.strings(r.field(doc, "unmatched_source"), "unmatched_source");
    d.unmatched_target = r.strings(r.field(doc, "unmatched_target"), "unmatched_target");
  }
  for (const auto& [key, value] : doc.items())
    if (!is_contract_member(key)) d.extra.emplace_back(key, value.dump());
  return d;
}

CorrespondenceDocument read_correspondence_json(const std::filesystem::path& path) {
  return parse_correspondence_json(read_file(path), path.string());
}

void write_correspondence_json(const CorrespondenceDocument& document, const std::filesystem::path& path) {
  write_file_atomically(path, format_correspondence_json(document));
}

std::vector<PartPair> resolve_pairs(const CorrespondenceDocument& d, const StructureGraph& source, const StructureGraph& target,
                                    std::string_view name) {
  const Reader r(name);
  if (d.source != source.name) throw r.error("source", "is '" + d.source + "', expected shape '" + source.name + "'");
  if (d.target != target.name) throw r.error("target", "is '" + d.target + "', expected shape '" + target.name + "'");
  std::vector<PartPair> out;
  for (std::size_t i = 0; i < d.pairs.size(); ++i) {
    const std::string path = "pairs[" + std::to_string(i) + "]";
    const auto s = source.find_part(d.pairs[i].first);
    if (!s) throw r.error(path + "[0]", "names unknown part '" + d.pairs[i].first + "' of shape '" + source.name + "'");
    const auto t = target.find_part(d.pairs[i].second);
    if (!t) throw r.error(path + "[1]", "names unknown part '" + d.pairs[i].second + "' of shape '" + target.name + "'");
    out.emplace_back(*s, *t);
  }
  // The unmatched lists must name real parts too, so a stale or hand-edited file is caught.
  const auto check = [&](const std::vector<std::string>& names, const StructureGraph& g, const char* member) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (!g.find_part(names[i]))
        throw r.error(std::string(member) + "[" + std::to_string(i) + "]",
                      "names unknown part '" + names[i] + "' of shape '" + g.name + "'");
  };
  check(d.unmatched_source, source, "unmatched_source");
  check(d.unmatched_target, target, "unmatched_target");
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace topomorph::storage
