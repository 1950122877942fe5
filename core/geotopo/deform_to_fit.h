// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: deform-to-fit of one assigned pair of groups (thesis §3.5 "Deform-to-fit", Fig. 3.8;
// ALGORITHM-NOTES "Deform-to-fit"; the code's DeformToFit::registerAndDeformNodes).
#pragma once

#include <span>
#include <vector>

#include "core/geotopo/deformed_shape.h"
#include "core/geotopo/shape_samples.h"

namespace topomorph {

/// How one source curve fitted to several target curves splits (thesis §3.5).
enum class SplitMode {
  Clone,           ///< m whole-part copies, one per target part (the code's `@k` clones)
  EqualLengthCut,  ///< m equal parameter ranges of the curve, in order along it
};

/// One search step: every part of `source` (a source group) is matched into `target` (a target group).
struct GroupAssignment {
  SearchGroupId source;
  SearchGroupId target;
  SplitMode split = SplitMode::Clone;
  bool operator==(const GroupAssignment&) const = default;
};

/// For each member of the source group (in member order), the target parts it is fitted to
/// (≥ 1 each): resolves many-to-many group pairs into one-to-one / one-to-many / many-to-one part
/// pairs by proximity of the member centres normalised in their group boxes (thesis §3.5): a greedy
/// one-to-one pairing by ascending distance, then every leftover target joins its nearest source
/// member (split) or every leftover source member its nearest target (merge).
[[nodiscard]] std::vector<std::vector<PartId>> resolve_part_targets(const SearchGroup& source, const SearchGroup& target);

/// True when `assignment` with SplitMode::EqualLengthCut is meaningful: a single source curve and
/// 2..max_pieces target parts, all curves.
[[nodiscard]] bool can_cut(const ShapeSamples& source, const ShapeSamples& target, SearchGroupId source_group,
                           SearchGroupId target_group, std::size_t max_pieces);

/// Fits every part of the source group onto its target parts in place: the source part takes the
/// target's exact shape, resampled to its own control count, at the target's position (curve: centre
/// and end matching, index-parameter polyline resampling; sheet: normal alignment, the best of the 8
/// corner pairings (U / V reversal, transpose), bilinear resampling; curve → sheet: the sheet's middle
/// iso-line along its longer side; sheet → curve: every row of the sheet set to the curve; one →
/// many: clones or equal-length pieces; curves → one sheet: one iso-line strip per curve, ordered
/// across the sheet). Sets instance targets, marks the parts fixed and moved, records the group target.
/// The target shape is never modified. Work is O(controls of the group × target parts).
/// \pre part_targets == resolve_part_targets(groups[a.source], target groups[a.target]).
void deform_to_fit(const ShapeSamples& source, const ShapeSamples& target, const GroupAssignment& assignment,
                   const std::vector<std::vector<PartId>>& part_targets, DeformedShape& state);

/// Resamples a control grid of su × sv points (sv = 1 for a polyline) to du × dv points by
/// (bi)linear interpolation in index parameters; `reverse_u` / `reverse_v` flip the source grid.
void resample_grid(std::span<const Vec3> from, std::size_t su, std::size_t sv, std::span<Vec3> to, std::size_t du, std::size_t dv,
                   bool reverse_u = false, bool reverse_v = false);

}  // namespace topomorph
