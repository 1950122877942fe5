// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: how an ingested graph agrees with a reference abstraction of the same parts (the
// authors' hand-made XML, or a generated benchmark shape): kinds, contacts, groups, geometry.
#pragma once

#include <cstddef>

#include "core/graph/structure_graph.h"

namespace topomorph {

/// Counts, so shapes can be pooled (add) before the rates are taken. Parts are matched by name.
struct IngestAgreement {
  std::size_t parts = 0;               ///< reference parts that the ingested graph has too
  std::size_t missing = 0;             ///< reference parts it lacks
  std::size_t curves = 0, sheets = 0;  ///< reference kinds of the matched parts
  std::size_t curves_agree = 0, sheets_agree = 0;
  /// Contacts as unordered pairs of part names (several contacts of one pair count once).
  std::size_t contacts_predicted = 0, contacts_truth = 0, contacts_correct = 0;
  /// Groups as sets of member names: found = the same set; same_kind = and the same kind.
  std::size_t groups_predicted = 0, groups_truth = 0, groups_found = 0, groups_same_kind = 0;
  /// Σ over matched parts of the mean distance between the two abstractions (dense samples,
  /// nearest points both ways), relative to the reference's bounding-box diagonal; by reference kind.
  double curve_distance = 0.0, sheet_distance = 0.0;

  void add(const IngestAgreement& other);
  [[nodiscard]] double kind_rate() const;            ///< agreeing kinds / matched parts (1 when none)
  [[nodiscard]] double contact_precision() const;    ///< correct / predicted (1 when none predicted)
  [[nodiscard]] double contact_recall() const;       ///< correct / truth (1 when no truth)
  [[nodiscard]] double group_precision() const;      ///< found / predicted (1 when none predicted)
  [[nodiscard]] double group_recall() const;         ///< found / truth (1 when no truth)
  [[nodiscard]] double mean_curve_distance() const;  ///< per reference curve; 0 when none
  [[nodiscard]] double mean_sheet_distance() const;  ///< per reference sheet; 0 when none
};

/// Compares `ingested` against `reference` (both valid graphs of the same shape).
[[nodiscard]] IngestAgreement compare_to_reference(const StructureGraph& ingested, const StructureGraph& reference);

}  // namespace topomorph
