// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a collection of shape files on disk.
#include "storage/shape_collection.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <optional>

#include "core/common/errors.h"

namespace topomorph::storage {
namespace fs = std::filesystem;

namespace {

/// Whether two files (one .xml, one .json) hold the same graph: part ids, kinds and control
/// points, contacts and group members. Generators are not compared (the XML has them estimated).
/// A file that cannot be read counts as different only when the other one can.
bool same_shape(const fs::path& a, const fs::path& b) {
  const auto read = [](const fs::path& p) -> std::optional<StructureGraph> {
    try {
      return read_shape(p, {.load_meshes = false, .validate = false});
    } catch (const Error&) {
      return std::nullopt;
    }
  };
  const auto ga = read(a), gb = read(b);
  if (!ga || !gb) return !ga && !gb;
  if (ga->part_count() != gb->part_count() || ga->contacts.size() != gb->contacts.size() ||
      ga->groups.size() != gb->groups.size())
    return false;
  for (PartId id : ga->parts.ids()) {
    const Part &pa = ga->parts[id], &pb = gb->parts[id];
    if (pa.name != pb.name || pa.kind() != pb.kind() || pa.controls() != pb.controls()) return false;
  }
  for (ContactId id : ga->contacts.ids())
    if (ga->contacts[id].a != gb->contacts[id].a || ga->contacts[id].b != gb->contacts[id].b) return false;
  for (GroupId id : ga->groups.ids())
    if (ga->groups[id].members != gb->groups[id].members) return false;
  return true;
}

}  // namespace

std::vector<fs::path> find_shape_files(const fs::path& collection) {
  std::error_code ec;
  fs::path dir = collection;
  if (fs::is_regular_file(dir, ec)) dir = dir.parent_path();  // a collection spec (collection.json): its folder
  if (!fs::is_directory(dir, ec)) throw MissingInput(collection.string() + ": no such collection folder");
  std::vector<fs::path> files;
  for (fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end; it != end;
       it.increment(ec)) {
    if (ec) throw MissingInput(dir.string() + ": cannot list (" + ec.message() + ")");
    const fs::path& p = it->path();
    if (p.filename().string().starts_with(".")) {
      if (it->is_directory(ec)) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file(ec) || !is_shape_file(p) || p.filename() == "collection.json") continue;
    files.push_back(p);
  }
  std::sort(files.begin(), files.end());  // directory order is unspecified; results must not depend on it
  std::map<std::string, fs::path> by_name;
  for (const fs::path& p : files) {
    const std::string name = p.stem().string();
    const auto [it, inserted] = by_name.emplace(name, p);
    if (inserted) continue;
    // The same shape in both formats beside each other (`convert` output): the XML is read. Two
    // files of one name that describe different shapes are refused, never one dropped silently.
    if (it->second.parent_path() == p.parent_path() && it->second.extension() != p.extension()) {
      if (!same_shape(it->second, p))
        throw InvalidInput(
            fmt::format("shape name '{}' is used by {} and {}, which describe different shapes (parts, "
                        "control points, contacts or groups differ); rename or remove one",
                        name, it->second.string(), p.string()));
      if (p.extension() == ".xml") it->second = p;
      continue;
    }
    throw InvalidInput(fmt::format("duplicate shape name '{}': {} and {} (shape names are file stems and must be unique)", name,
                                   it->second.string(), p.string()));
  }
  std::vector<fs::path> out;
  for (const auto& [name, path] : by_name) out.push_back(path);
  if (out.empty()) throw MissingInput(dir.string() + ": no shape files (.xml, .json) in the collection");
  return out;
}

ShapeCollection read_shape_collection(const fs::path& collection, bool skip_bad, std::size_t at_least,
                                      const ReadShapeOptions& options) {
  ShapeCollection c;
  const auto files = find_shape_files(collection);
  std::vector<std::string> bad;
  for (const fs::path& file : files) {
    try {
      c.graphs.push_back(read_shape(file, options));
      c.paths.push_back(file.string());
    } catch (const Error& e) {
      bad.push_back(e.what());
      if (skip_bad) c.skipped.push_back({file.string(), e.what()});
    }
  }
  if (!bad.empty() && !skip_bad) {
    std::string text = fmt::format(
        "{} of {} shape files cannot be read (nothing was computed; --skip-bad leaves them out):", bad.size(), files.size());
    for (const auto& b : bad) text += "\n  " + b;
    throw FormatError(text);
  }
  if (c.graphs.size() < at_least)
    throw InvalidInput(
        fmt::format("{}: {} readable shape(s), at least {} needed", collection.string(), c.graphs.size(), at_least));
  return c;
}

}  // namespace topomorph::storage
