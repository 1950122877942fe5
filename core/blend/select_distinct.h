// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the k most distinct in-betweens of a pair (thesis §4.4.7: k-medoids, not the code's
// k-means).
#pragma once

#include <cstddef>
#include <vector>

#include "core/blend/blend_path.h"
#include "core/blend/inbetween_descriptor.h"

namespace topomorph {

/// k-medoids of n items under a distance matrix (row-major n × n, symmetric, zero diagonal).
struct MedoidsResult {
  std::vector<std::size_t> medoids;     ///< k item indices, in the order BUILD chose them
  std::vector<std::size_t> assignment;  ///< per item, the index into `medoids` of its nearest medoid
  double cost = 0.0;                    ///< Σ distance of each item to its medoid
};

/// PAM (Kaufman & Rousseeuw 1990): the greedy BUILD phase, then SWAP until no medoid / non-medoid
/// exchange lowers the total cost (at most `max_swaps` exchanges). Deterministic: ties go to the
/// lower index. k is clamped to n. O(k · n²) per SWAP round.
/// \throw InvalidInput when distances.size() != n².
[[nodiscard]] MedoidsResult k_medoids(const std::vector<double>& distances, std::size_t n, std::size_t k,
                                      std::size_t max_swaps = 1000);

/// One in-between of a set of paths: path position in the vector and index into its inbetweens.
struct InBetweenRef {
  std::size_t path = 0;
  std::size_t index = 0;
  bool operator==(const InBetweenRef&) const = default;
};

/// The k distinct in-betweens among the kept ones of `paths` (those whose scores pass; descriptors are
/// computed for those that have none): k-medoids under
/// descriptor_distance (D2 geometry + normalised-Laplacian spectrum, weights in `options`). Returns the
/// medoids ordered by (path, index); fewer when fewer in-betweens are kept.
[[nodiscard]] std::vector<InBetweenRef> select_distinct_inbetweens(const std::vector<BlendPath>& paths, std::size_t k,
                                                                   const DescriptorOptions& options = {});

}  // namespace topomorph
