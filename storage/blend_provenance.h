// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: where an in-between graph file came from (`topomorph blend-at` writes it beside the
// graph as FILE.blend.json; `topomorph mesh FILE` reads it to rebuild the in-between's meshes).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace topomorph::storage {

/// The inputs of one in-between: enough to re-evaluate it (same plan, default schedule, same t).
/// JSON: {"format": "topomorph-blend-provenance", "version": 1, "source": PATH, "target": PATH,
/// "correspondence": PATH | null, "t": NUMBER, "parts": [NAME, ...]}. Relative paths are relative
/// to the folder of the provenance file.
struct BlendProvenance {
  std::filesystem::path source;  ///< source shape file (.xml / .json)
  std::filesystem::path target;  ///< target shape file
  /// Correspondence file (correspondence.txt format or our JSON contract); nullopt: GeoTopo
  /// (correspond() with default options) was used.
  std::optional<std::filesystem::path> correspondence;
  double t = 0.0;  ///< global time in [0, 1] along the default schedule (or the part-blend ratio)
  /// Source part names of a part blend (thesis §5.1.1, blend_parts); empty: a full blend.
  std::vector<std::string> parts;
  bool operator==(const BlendProvenance&) const = default;
};

/// The provenance file of a graph file: "<graph file>.blend.json" (FILE.json → FILE.json.blend.json).
[[nodiscard]] std::filesystem::path provenance_path(const std::filesystem::path& graph_file);

/// JSON text of a provenance record (paths as given).
[[nodiscard]] std::string format_blend_provenance(const BlendProvenance& provenance);
/// Parses the JSON text; `name` is used in messages.
/// \throw FormatError naming `name` and the field: not JSON, wrong format tag or version, a missing
/// or mistyped field, t not finite or outside [0, 1].
[[nodiscard]] BlendProvenance parse_blend_provenance(std::string_view text, std::string_view name);
/// Reads a provenance file; relative paths in it are resolved against its folder.
/// \throw MissingInput, FormatError.
[[nodiscard]] BlendProvenance read_blend_provenance(const std::filesystem::path& path);
/// Writes a provenance file atomically (paths as given). \throw CannotCreate, IoError.
void write_blend_provenance(const BlendProvenance& provenance, const std::filesystem::path& path);

}  // namespace topomorph::storage
