// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: k-medoids of a shape collection — PAM (Kaufman & Rousseeuw 1990) BUILD + SWAP with the
// FastPAM1 swap evaluation of Schubert & Rousseeuw 2019 ("Faster k-Medoids Clustering: Improving the
// PAM, CLARA, and CLARANS Algorithms", SISAP 2019), which takes the same swaps as PAM in O(n²) instead
// of O(k n²) per iteration.
#pragma once

#include <cstddef>
#include <vector>

#include "core/collection/distance_matrix.h"

namespace topomorph {

struct KMedoidsOptions {
  std::size_t k = 2;             ///< medoids wanted, 1 ≤ k ≤ n
  std::size_t max_swaps = 1000;  ///< SWAP iterations at most (each performs the best improving swap)
  MissingDistance missing = MissingDistance::LargestFinite;
};

struct KMedoidsResult {
  std::vector<std::size_t> medoids;     ///< k shape indices, ascending
  std::vector<std::size_t> assignment;  ///< per shape, index into `medoids` of its nearest medoid (ties: lower index)
  double cost = 0.0;                    ///< Σ_i d(i, nearest medoid) (TD of the paper), missing pairs as the fill value
  double build_cost = 0.0;              ///< the same after BUILD, before any swap
  std::size_t swaps = 0;                ///< swaps performed
  bool converged = false;               ///< no improving swap was left (false: stopped by max_swaps)
};

/// Partitions the n shapes around k medoids minimising the total distance of every shape to its
/// nearest medoid. BUILD adds the medoids greedily (first the shape of least distance sum, then each
/// time the shape that lowers the total most); SWAP then repeatedly performs the (medoid, non-medoid)
/// exchange that lowers the total most, FastPAM1-style (one pass over the shapes per candidate
/// evaluates all k removals at once from each shape's nearest and second-nearest medoid distance),
/// until no exchange lowers it by more than 10⁻¹² of the total (round-off never makes it cycle).
/// Deterministic: ties go to the lower shape index, then the lower medoid slot.
/// Cost: BUILD O(k n²), each swap iteration O(n² + n k).
/// \param d  n × n symmetric distances (symmetrized() for directed ones)
/// \throw InvalidInput when k = 0 or k > n, d is not symmetric, or a pair is missing under Reject
[[nodiscard]] KMedoidsResult k_medoids(const DistanceMatrix& d, const KMedoidsOptions& options);

}  // namespace topomorph
