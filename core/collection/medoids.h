// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: topological medoids (thesis §3.6.1, "Topological medoids"): the shape of a set with the
// smallest sum of correspondence distances to the others.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "core/collection/distance_matrix.h"

namespace topomorph {

struct MedoidOptions {
  MissingDistance missing = MissingDistance::LargestFinite;
};

/// The medoid of one set of shapes.
struct Medoid {
  std::size_t shape = 0;      ///< index into the distance matrix
  double distance_sum = 0.0;  ///< Σ over the set of d(shape, other), missing pairs counted as the fill value
  std::size_t members = 0;    ///< shapes in the set
  std::size_t missing = 0;    ///< missing pairs inside that sum
  bool operator==(const Medoid&) const = default;
};

/// The member m of `members` minimising Σ_{j ∈ members} d(m, j) (row m of d; the sum runs over the
/// other members, d(m, m) = 0). Ties go to the member with the lower index. A missing pair counts
/// as missing_fill(d, options.missing) — with LargestFinite, the largest finite distance of the whole
/// matrix, so a shape whose pairs failed is not preferred.
/// Cost O(|members|²).
/// \param members  indices into d, non-empty, distinct, each < d.size()
/// \throw InvalidInput on an empty set, a repeated or out-of-range member, or a missing pair under
///        MissingDistance::Reject (naming it)
[[nodiscard]] Medoid medoid(const DistanceMatrix& d, const std::vector<std::size_t>& members, const MedoidOptions& options = {});

/// Sentinel of group_medoids(): the shape belongs to no group.
inline constexpr std::size_t kNoGroup = std::numeric_limits<std::size_t>::max();

/// The medoid of every group: shapes i with group_of[i] = g form group g (g = 0 .. G−1, G = the
/// largest group id + 1); shapes with kNoGroup are left out. Result g is group g's medoid.
/// \throw InvalidInput when group_of.size() != d.size() or a group id below G has no member; as medoid()
[[nodiscard]] std::vector<Medoid> group_medoids(const DistanceMatrix& d, const std::vector<std::size_t>& group_of,
                                                const MedoidOptions& options = {});

/// One labelled set's medoid.
struct LabelMedoid {
  std::string label;
  Medoid medoid;
  bool operator==(const LabelMedoid&) const = default;
};

/// The medoid of every label's shapes (per category, when categories are known), labels in order of
/// first appearance; shapes with an empty label are left out.
/// \throw InvalidInput when labels.size() != d.size(); as medoid()
[[nodiscard]] std::vector<LabelMedoid> label_medoids(const DistanceMatrix& d, const std::vector<std::string>& labels,
                                                     const MedoidOptions& options = {});

}  // namespace topomorph
