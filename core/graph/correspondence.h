// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a part correspondence between two structural graphs (thesis §3.3).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/common/ids.h"

namespace topomorph {

class StructureGraph;

/// k source parts ↔ m target parts: 1→1 match, 1→m split, k→1 merge.
struct PartMatch {
  std::vector<PartId> source;
  std::vector<PartId> target;
  bool operator==(const PartMatch&) const = default;
};

/// A correspondence from a source graph to a target graph; parts named nowhere are unmatched.
struct Correspondence {
  std::vector<PartMatch> matches;

  /// Every (source part, target part) pair the matches imply, sorted and unique.
  [[nodiscard]] std::vector<std::pair<PartId, PartId>> pairs() const;
  bool operator==(const Correspondence&) const = default;
};

/// The same, by part names, as files store it.
struct NamedPartMatch {
  std::vector<std::string> source;
  std::vector<std::string> target;
  bool operator==(const NamedPartMatch&) const = default;
};

/// Resolves names against the two graphs. Throws NotFound naming the shape and the part.
[[nodiscard]] Correspondence resolve_names(const std::vector<NamedPartMatch>& named, const StructureGraph& source,
                                           const StructureGraph& target);

/// Source parts and target parts that no match names, ascending.
[[nodiscard]] std::vector<PartId> unmatched_source(const Correspondence& c, const StructureGraph& source);
[[nodiscard]] std::vector<PartId> unmatched_target(const Correspondence& c, const StructureGraph& target);

}  // namespace topomorph
