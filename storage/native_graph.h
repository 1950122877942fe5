// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the native graph format, JSON (documented in README, "Native graph format").
#pragma once

#include <string>
#include <string_view>

#include "core/graph/structure_graph.h"
#include "core/graph/validate.h"

namespace topomorph::storage {

/// Version written into, and required of, every native graph file.
inline constexpr int kNativeGraphVersion = 1;

/// Parses a native graph document. Group kinds and generators are taken as written when present.
/// Part ids that do not exist (a contact's `parts`, a group's `members`) make the graph invalid
/// rather than unreadable: each is appended to `references` (where = "name: contacts[2].parts[1]")
/// and the contact, or the member, is left out. Without `references` they are thrown, every one of
/// them in one FormatError.
/// \throw FormatError naming `name` and the JSON path of the offending field (e.g. parts[3].points).
[[nodiscard]] StructureGraph parse_native_graph(std::string_view text, std::string_view name,
                                                std::vector<ValidationIssue>* references = nullptr);

/// The native JSON of a graph (exact numbers): parse(format(g)) == g, meshes aside.
[[nodiscard]] std::string format_native_graph(const StructureGraph& graph);

}  // namespace topomorph::storage
