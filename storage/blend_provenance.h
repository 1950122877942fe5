// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the provenance sidecar of a graph written by `topomorph blend-at` — FILE.blend.json next
// to FILE — so a later command (`topomorph mesh FILE`) can recompute the in-between, its per-part
// local times and the parts' input meshes:
//   {"format": "topomorph-blend-at", "version": 1, "source": "a.xml", "target": "b.xml",
//    "correspondence": "geotopo" | "path/to/correspondence.txt" | "path/to/pair.json",
//    "t": 0.5, "parts": ["back", "seat"], "graph": "out.json"}
// Paths are absolute (the sidecar may be read from anywhere); `parts` is empty for a full blend
// (the default schedule) and names source parts for part blending (thesis §5.1.1).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace topomorph::storage {

inline constexpr const char* kBlendProvenanceFormat = "topomorph-blend-at";
inline constexpr int kBlendProvenanceVersion = 1;
/// The correspondence value meaning "computed by GeoTopo's correspond() with its defaults".
inline constexpr const char* kGeoTopoCorrespondence = "geotopo";

struct BlendProvenance {
  std::filesystem::path source;
  std::filesystem::path target;
  std::string correspondence = kGeoTopoCorrespondence;  ///< "geotopo" or a file path
  double t = 0.5;
  std::vector<std::string> parts;  ///< source part names (part blending); empty = full blend
  std::filesystem::path graph;     ///< the graph file the sidecar describes
  bool operator==(const BlendProvenance&) const = default;
};

/// FILE + ".blend.json".
[[nodiscard]] std::filesystem::path blend_provenance_path(const std::filesystem::path& graph_file);

[[nodiscard]] std::string format_blend_provenance(const BlendProvenance& p);
/// \throw FormatError naming `name` and the member
[[nodiscard]] BlendProvenance parse_blend_provenance(std::string_view text, std::string_view name);
/// Writes blend_provenance_path(p.graph) atomically. \throw CannotCreate, IoError
void write_blend_provenance(const BlendProvenance& p);
/// Reads the sidecar of `graph_file`. \throw MissingInput when absent, FormatError
[[nodiscard]] BlendProvenance read_blend_provenance(const std::filesystem::path& graph_file);

}  // namespace topomorph::storage
