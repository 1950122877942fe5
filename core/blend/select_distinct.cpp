// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the k most distinct in-betweens of a pair.
#include "core/blend/select_distinct.h"

#include <algorithm>
#include <tuple>

#include "core/collection/k_medoids.h"

namespace topomorph {

std::vector<InBetweenRef> select_distinct_inbetweens(const std::vector<BlendPath>& paths, std::size_t k,
                                                     const DescriptorOptions& options) {
  std::vector<InBetweenRef> items;
  std::vector<InBetweenDescriptor> descriptors;
  for (std::size_t p = 0; p < paths.size(); ++p)
    for (std::size_t i = 0; i < paths[p].inbetweens.size(); ++i) {
      const InBetween& ib = paths[p].inbetweens[i];
      if (!ib.scores.is_plausible()) continue;
      items.push_back({p, i});
      descriptors.push_back(ib.descriptor ? *ib.descriptor : describe_shape(ib.graph));
    }
  const std::size_t n = items.size();
  k = std::min(k, n);
  if (k == 0) return {};
  DistanceMatrix distances(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      distances.set_symmetric(i, j, descriptor_distance(descriptors[i], descriptors[j], options));
  const KMedoidsResult medoids = k_medoids(distances, {.k = k});
  std::vector<InBetweenRef> out;
  for (std::size_t m : medoids.medoids) out.push_back(items[m]);
  std::sort(out.begin(), out.end(),
            [](const InBetweenRef& a, const InBetweenRef& b) { return std::tie(a.path, a.index) < std::tie(b.path, b.index); });
  return out;
}

}  // namespace topomorph
