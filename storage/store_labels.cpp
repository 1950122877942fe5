// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: categories and part labels of a store's shapes.
#include "storage/store_labels.h"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "storage/file_util.h"
#include "storage/json_fields.h"
#include "storage/labels_io.h"
#include "storage/native_graph.h"

namespace topomorph::storage {
namespace fs = std::filesystem;

namespace {

/// The deepest folder every path lies in (lexically; empty when they share none).
fs::path shared_folder(const std::vector<fs::path>& files) {
  if (files.empty()) return {};
  fs::path shared = files.front().parent_path();
  for (const fs::path& f : files) {
    const fs::path dir = f.parent_path();
    fs::path common;
    auto a = shared.begin(), b = dir.begin();
    for (; a != shared.end() && b != dir.end() && *a == *b; ++a, ++b) common /= *a;
    shared = common;
  }
  return shared;
}

/// Categories from a generated collection's collection.json, when it names every shape.
bool categories_from_file(const fs::path& file, const AllPairsManifest& manifest, StoreLabels& out) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(file));
  } catch (const std::exception&) {
    return false;
  }
  if (!j.is_object() || member_or<std::string>(j, "format", "") != "topomorph-collection" || !j.contains("shapes") ||
      !j["shapes"].is_array())
    return false;
  std::map<std::string, std::string> by_name;
  for (const auto& s : j["shapes"])
    if (s.is_object() && s.contains("name") && s["name"].is_string() && s.contains("category") && s["category"].is_string())
      by_name[s["name"].get<std::string>()] = s["category"].get<std::string>();
  std::vector<std::string> categories;
  for (const StoreShape& s : manifest.shapes) {
    const auto it = by_name.find(s.name);
    if (it == by_name.end() || it->second.empty()) return false;
    categories.push_back(it->second);
  }
  out.categories = std::move(categories);
  out.category_source = CategorySource::CollectionFile;
  out.category_file = file.string();
  return true;
}

}  // namespace

const char* to_string(CategorySource source) {
  switch (source) {
    case CategorySource::None:
      return "none";
    case CategorySource::CollectionFile:
      return "collection.json";
    case CategorySource::Folders:
      return "folders";
  }
  return "none";
}

std::vector<StructureGraph> store_graphs(const AllPairsManifest& manifest) {
  std::vector<StructureGraph> graphs;
  graphs.reserve(manifest.shapes.size());
  for (const StoreShape& s : manifest.shapes) {
    try {
      graphs.push_back(parse_native_graph(s.graph_json, s.name));
    } catch (const Error& e) {
      throw StoreError(fmt::format("the store's graph of shape '{}' cannot be read: {}", s.name, e.what()));
    }
    if (graphs.back().part_count() != s.part_count)
      throw StoreError(fmt::format("the store's graph of shape '{}' has {} parts, its record says {}", s.name,
                                   graphs.back().part_count(), s.part_count));
  }
  return graphs;
}

StoreLabels find_store_labels(const AllPairsManifest& manifest, const std::vector<StructureGraph>& graphs) {
  TOPOMORPH_CHECK(graphs.size() == manifest.shapes.size(),
                  fmt::format("find_store_labels: {} graphs for {} shapes", graphs.size(), manifest.shapes.size()));
  const std::size_t n = manifest.shapes.size();
  StoreLabels out;
  out.categories.assign(n, "");
  if (n == 0) return out;
  std::vector<fs::path> files;
  for (const StoreShape& s : manifest.shapes) files.push_back(fs::path(s.source_path).lexically_normal());
  const fs::path shared = shared_folder(files);

  fs::path folder = shared;
  bool found = false;
  for (int up = 0; up < 3 && !found; ++up) {
    found = categories_from_file(folder / "collection.json", manifest, out);
    if (!folder.has_parent_path() || folder.parent_path() == folder) break;
    folder = folder.parent_path();
  }
  if (!found) {
    std::size_t with = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const fs::path relative = files[i].lexically_relative(shared);
      if (std::distance(relative.begin(), relative.end()) >= 2) {
        out.categories[i] = relative.begin()->string();
        ++with;
      }
    }
    if (with > 0) out.category_source = CategorySource::Folders;
  }

  std::vector<PartLabels> labels;
  for (std::size_t i = 0; i < n; ++i) {
    const fs::path path = labels_path_for(manifest.shapes[i].source_path);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      if (out.labels_problem.empty()) out.labels_problem = path.string() + " not found";
      continue;
    }
    ++out.labels_found;
    try {
      labels.push_back(read_labels(path, graphs[i]));
    } catch (const Error& e) {
      if (out.labels_problem.empty()) out.labels_problem = e.what();
    }
  }
  if (labels.size() == n) {
    out.part_labels = std::move(labels);
    out.labels_problem.clear();
  } else if (out.labels_found == 0) {
    out.labels_problem = fmt::format("no .labels file beside the shapes' source files (first looked for: {})",
                                     labels_path_for(manifest.shapes.front().source_path).string());
  } else {
    out.labels_problem =
        fmt::format("labels of {} of {} shapes found ({}); scores need all", out.labels_found, n, out.labels_problem);
  }
  return out;
}

}  // namespace topomorph::storage
