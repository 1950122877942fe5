// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a contact (edge) between two parts of a structural graph.
#pragma once

#include <string>
#include <vector>

#include "core/common/ids.h"
#include "core/common/math.h"

namespace topomorph {

/// A parametric position on a part: (u, v) in [0,1]²; curves use u only (v is kept as read).
struct PartCoord {
  double u = 0.0;
  double v = 0.0;
  bool operator==(const PartCoord&) const = default;
};

/// POINT: parts touch at one place; LINE: along a polyline of coordinates (sheet-sheet seams).
enum class ContactKind { Point, Line };

/// Contact between parts a and b, with the contact coordinates on each side (same count).
struct Contact {
  std::string name;  ///< label, e.g. "Seat : LegBackLeft"
  PartId a;
  PartId b;
  ContactKind kind = ContactKind::Point;
  std::vector<PartCoord> coords_a;  ///< >= 1 coordinates on part a
  std::vector<PartCoord> coords_b;  ///< >= 1 coordinates on part b

  /// The representative coordinate on a side: the middle entry, as the original's Link::position.
  [[nodiscard]] const PartCoord& middle_a() const { return coords_a[coords_a.size() / 2]; }
  [[nodiscard]] const PartCoord& middle_b() const { return coords_b[coords_b.size() / 2]; }
  [[nodiscard]] bool touches(PartId p) const { return a == p || b == p; }
  [[nodiscard]] PartId other(PartId p) const { return a == p ? b : a; }

  bool operator==(const Contact&) const = default;
};

[[nodiscard]] const char* to_string(ContactKind kind);

}  // namespace topomorph
