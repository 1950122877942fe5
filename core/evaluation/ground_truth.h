// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: ground-truth part pairs of a shape pair, from part labels or a reference correspondence
// (thesis §3.6.2, "Ground truth correspondences").
#pragma once

#include <string_view>
#include <utility>
#include <vector>

#include "core/common/ids.h"
#include "core/graph/correspondence.h"
#include "core/graph/part_labels.h"

namespace topomorph {

/// One (source part, target part) pair.
using PartPair = std::pair<PartId, PartId>;

/// Granularity of the ground truth (thesis §3.6.2): Fine matches labels as deep as both shapes
/// allow; Coarse matches the first label component only ("leg", "back", "wheel").
enum class LabelLevel { Fine, Coarse };

[[nodiscard]] const char* to_string(LabelLevel level);

/// The dot-separated components of a label: "leg.front.left" → {"leg", "front", "left"}.
/// Views into `label`; an empty label has one empty component.
[[nodiscard]] std::vector<std::string_view> label_components(std::string_view label);

/// Ground-truth pairs between two labelled shapes, sorted and unique.
///
/// Fine level: a part corresponds to the parts of the other shape under the longest prefix of its
/// label (whole components) that the other shape has — the same label, or any label below that
/// prefix. So two four-legged chairs match leg for leg ("leg.front.left" ↔ "leg.front.left"), a
/// four-legged chair's legs all match a swivel base's "leg.post" and "leg.foot" parts (shared
/// prefix "leg"), and a bicycle's "wheel.rear" matches a tricycle's "wheel.rear.left" and
/// "wheel.rear.right". A part whose first component the other shape lacks is unmatched. The rule
/// is applied from both shapes and the pairs are united, so swapping source and target swaps the
/// pairs and nothing else: (s, t) is a pair when t is among the parts sharing the longest label
/// prefix with s, or s among those sharing the longest prefix with t.
/// Coarse level: (s, t) is a pair when their first components are equal.
///
/// \param source, target  one label per part of each shape (PartLabels, indexed by PartId).
/// \return pairs of (source part, target part) ids, ascending.
[[nodiscard]] std::vector<PartPair> ground_truth_pairs(const PartLabels& source, const PartLabels& target, LabelLevel level);

/// Ground truth given as a reference correspondence (e.g. the authors' correspondence.txt after
/// storage::read_correspondence_txt and resolve_names): every pair its matches imply, ascending.
[[nodiscard]] std::vector<PartPair> ground_truth_pairs(const Correspondence& reference);

}  // namespace topomorph
