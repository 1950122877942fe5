// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the k most distinct in-betweens of a pair (thesis §4.4.7: k-medoids, not the code's
// k-means; the PAM of core/collection/k_medoids.h).
#pragma once

#include <cstddef>
#include <vector>

#include "core/blend/blend_path.h"
#include "core/blend/inbetween_descriptor.h"

namespace topomorph {

/// One in-between of a set of paths: path position in the vector and index into its inbetweens.
struct InBetweenRef {
  std::size_t path = 0;
  std::size_t index = 0;
  bool operator==(const InBetweenRef&) const = default;
};

/// The k distinct in-betweens among the kept ones of `paths` (those whose scores pass; descriptors are
/// computed for those that have none): k-medoids under
/// descriptor_distance (D2 geometry + normalised-Laplacian spectrum, weights in `options`; PAM BUILD +
/// SWAP with FastPAM1 swaps, core/collection/k_medoids.h). Returns the
/// medoids ordered by (path, index); fewer when fewer in-betweens are kept.
[[nodiscard]] std::vector<InBetweenRef> select_distinct_inbetweens(const std::vector<BlendPath>& paths, std::size_t k,
                                                                   const DescriptorOptions& options = {});

}  // namespace topomorph
