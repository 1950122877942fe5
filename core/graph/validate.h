// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: structural validation of a graph.
#pragma once

#include <string>
#include <vector>

#include "core/graph/structure_graph.h"

namespace topomorph {

/// One problem: `where` names the element ("part 'Seat'", "contact 3 'Seat : Leg'", "group 1"),
/// `message` says what is wrong.
struct ValidationIssue {
  std::string where;
  std::string message;
  [[nodiscard]] std::string text() const { return where + ": " + message; }
};

/// Every problem found, in a stable order (parts, contacts, groups); empty means valid.
/// Checks: no parts, empty or duplicate part names, empty control grids, sheet grids that do not
/// match their counts, non-finite control / mesh / contact coordinates, mesh faces out of range,
/// contacts naming missing parts or touching one part twice, contact coordinates outside [0,1] or
/// missing, groups with fewer than 2 members, missing or repeated members, parts in two groups.
[[nodiscard]] std::vector<ValidationIssue> validate(const StructureGraph& graph);

}  // namespace topomorph
