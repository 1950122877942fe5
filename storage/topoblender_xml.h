// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the original TopoBlender XML graph format (ORIGINAL-CODE-FACTS §1.1).
#pragma once

#include <string>
#include <string_view>

#include "core/graph/structure_graph.h"
#include "core/graph/validate.h"

namespace topomorph::storage {

/// Parses a TopoBlender `<document>`: `node` (id, type CURVE|SHEET, mesh, controls, point, weights),
/// `edge` (id, type POINT|LINE, two `n`, two `coord` of `uv`), `group` (member `n`). Unlike the
/// original, the edge type is read (computed only when absent) and unknown group members are errors.
/// Meshes are not loaded (the caller resolves `mesh` paths). Symmetries are not yet analysed.
/// A document type declaration that defines entities or names an external DTD is refused (XML
/// external entities and entity expansion; nothing is ever fetched or expanded).
///
/// References to nodes that do not exist (an edge's or a group's `n`) make the graph invalid
/// rather than unreadable: each one is appended to `references` ("name:LINE: edge 'x'", "names
/// unknown node 'ghost'") and the edge, or the group member, is left out of the graph. Without
/// `references` they are thrown, every one of them in one FormatError.
/// \throw FormatError naming `name`, the line, and the node / edge / group concerned.
[[nodiscard]] StructureGraph parse_topoblender_xml(std::string_view text, std::string_view name,
                                                   std::vector<ValidationIssue>* references = nullptr);

/// The XML text of a graph, laid out as the original writes it; numbers are exact, so
/// parse(format(g)) == g for the abstraction, contacts and group members.
[[nodiscard]] std::string format_topoblender_xml(const StructureGraph& graph);

}  // namespace topomorph::storage
