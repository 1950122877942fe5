// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the original TopoBlender XML graph format (ORIGINAL-CODE-FACTS §1.1).
#pragma once

#include <string>
#include <string_view>

#include "core/graph/structure_graph.h"

namespace topomorph::storage {

/// Parses a TopoBlender `<document>`: `node` (id, type CURVE|SHEET, mesh, controls, point, weights),
/// `edge` (id, type POINT|LINE, two `n`, two `coord` of `uv`), `group` (member `n`). Unlike the
/// original, the edge type is read (computed only when absent) and unknown group members are errors.
/// Meshes are not loaded (the caller resolves `mesh` paths). Symmetries are not yet analysed.
/// \throw FormatError naming `name`, the line, and the node / edge / group concerned.
[[nodiscard]] StructureGraph parse_topoblender_xml(std::string_view text, std::string_view name);

/// The XML text of a graph, laid out as the original writes it; numbers are exact, so
/// parse(format(g)) == g for the abstraction, contacts and group members.
[[nodiscard]] std::string format_topoblender_xml(const StructureGraph& graph);

}  // namespace topomorph::storage
