// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the identity of an all-pairs run — its collection (every shape's name and graph), the
// matcher, the seed and every matcher parameter — kept in the store's manifest.json.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace topomorph::storage {

/// One shape as the store records it.
struct StoreShape {
  std::string name;         ///< file stem, unique in the collection
  std::string source_path;  ///< the file it was read from, as given on the command line
  std::string graph_json;   ///< native graph text (storage::format_native_graph), so the store is self-contained
  std::uint32_t part_count = 0;
  bool operator==(const StoreShape&) const = default;
};

/// A file left out of the run by --skip-bad, with the reason.
struct SkippedShape {
  std::string path;
  std::string reason;
  bool operator==(const SkippedShape&) const = default;
};

/// Everything that identifies an all-pairs run: a store only ever holds results of one manifest.
struct AllPairsManifest {
  std::string method;  ///< "geotopo" or "baseline"
  std::uint64_t seed = 0;
  /// Every matcher parameter as canonical `key=value` lines (storage/run_parameters.h;
  /// workers::describe_parameters), stored as the manifest's "parameters" array.
  std::string parameters;
  std::vector<StoreShape> shapes;  ///< index = shape id
  std::vector<SkippedShape> skipped;
  std::string tool_version;  ///< topomorph version that created the store

  /// FNV-1a over every shape's name and graph text, 16 hex digits. Paths are not included, so a
  /// moved collection is still the same collection.
  [[nodiscard]] std::string fingerprint() const;
  /// FNV-1a over the fingerprint, method, seed and parameters: what batch files are stamped with.
  [[nodiscard]] std::string run_fingerprint() const;
  /// "75 shapes, method geotopo, seed 0, fingerprint …" for messages.
  [[nodiscard]] std::string description() const;
};

/// The manifest.json text of `m` (format, schema version, run kind, fingerprint, …).
[[nodiscard]] std::string format_allpairs_manifest(const AllPairsManifest& m);

/// Reads `dir`/manifest.json and checks its format, schema version, kind and fingerprint.
/// \throw MissingInput when `dir` holds no store; StoreError naming the file for anything else
[[nodiscard]] AllPairsManifest read_allpairs_manifest(const std::filesystem::path& dir);

}  // namespace topomorph::storage
