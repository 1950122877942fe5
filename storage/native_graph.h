// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the native graph format, JSON (documented in README, "Native graph format").
#pragma once

#include <string>
#include <string_view>

#include "core/graph/structure_graph.h"

namespace topomorph::storage {

/// Version written into, and required of, every native graph file.
inline constexpr int kNativeGraphVersion = 1;

/// Parses a native graph document. Group kinds and generators are taken as written when present.
/// \throw FormatError naming `name` and the JSON path of the offending field (e.g. parts[3].points).
[[nodiscard]] StructureGraph parse_native_graph(std::string_view text, std::string_view name);

/// The native JSON of a graph (exact numbers): parse(format(g)) == g, meshes aside.
[[nodiscard]] std::string format_native_graph(const StructureGraph& graph);

}  // namespace topomorph::storage
