// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a part correspondence between two structural graphs (thesis §3.3).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/common/ids.h"

namespace topomorph {

class StructureGraph;

/// Where a match came from. The energy of a GeoTopo result belongs to its search's matches only;
/// the others were added to the reported correspondence afterwards.
enum class MatchOrigin : std::uint8_t {
  Search = 0,     ///< assigned by the beam search (GeoTopo) or the matcher itself (baseline)
  Coverage = 1,   ///< coverage completion: a target part lying on a source part (ReportingOptions::cover_distance)
  Expansion = 2,  ///< repeated-group expansion: members of matched arrays paired as a whole
  Given = 3,      ///< read from a file (correspondence.txt, a prediction JSON)
};

/// How a 1 → m match divides its source part (thesis §3.5 "split"; blending follows it).
enum class SplitForm : std::uint8_t {
  None = 0,   ///< not a split, or unknown (a file's 1 → m record)
  Clone = 1,  ///< the whole source part is copied onto every target part
  Cut = 2,    ///< the source curve is cut into m equal parameter ranges, one per target part
};

/// k source parts ↔ m target parts: 1→1 match, 1→m split, k→1 merge.
struct PartMatch {
  std::vector<PartId> source;
  std::vector<PartId> target;
  MatchOrigin origin = MatchOrigin::Search;
  SplitForm split = SplitForm::None;
  /// SplitForm::Cut only: pieces[k] is the piece (0-based, in increasing u of the source curve) that
  /// target[k] received; empty otherwise.
  std::vector<std::uint16_t> pieces{};
  bool operator==(const PartMatch&) const = default;
};

/// A correspondence from a source graph to a target graph; parts named nowhere are unmatched. A part
/// may appear in several matches (a search match and a coverage match, or two targets' merges);
/// join_shared_parts() gives the partition view.
struct Correspondence {
  std::vector<PartMatch> matches;

  /// Every (source part, target part) pair the matches imply, sorted and unique.
  [[nodiscard]] std::vector<std::pair<PartId, PartId>> pairs() const;
  bool operator==(const Correspondence&) const = default;
};

/// The same correspondence with every set of matches that share a part (on either side) joined into
/// one k → m match, so each part appears in at most one match (a joined match implies all k × m
/// pairs, possibly more than its pieces named). A joined match keeps origin Search
/// when any of its pieces had it (else the first piece's origin); a match made of one Cut split
/// keeps it, any other joined 1 → m becomes a Clone split. Matches are sorted by (source, target).
[[nodiscard]] Correspondence join_shared_parts(const Correspondence& c);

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
