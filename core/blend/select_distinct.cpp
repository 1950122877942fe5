// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the k most distinct in-betweens of a pair.
#include "core/blend/select_distinct.h"

#include <algorithm>
#include <limits>
#include <tuple>

#include "core/common/errors.h"

namespace topomorph {

MedoidsResult k_medoids(const std::vector<double>& d, std::size_t n, std::size_t k, std::size_t max_swaps) {
  if (d.size() != n * n)
    throw InvalidInput("k-medoids: distance matrix has " + std::to_string(d.size()) + " entries for " + std::to_string(n) +
                       " items");
  MedoidsResult out;
  k = std::min(k, n);
  if (k == 0) {
    out.assignment.assign(n, 0);
    return out;
  }
  const auto at = [&](std::size_t i, std::size_t j) { return d[i * n + j]; };
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  std::vector<bool> is_medoid(n, false);
  // BUILD: the item with the least total distance, then each time the one lowering the cost most.
  for (std::size_t m = 0; m < k; ++m) {
    std::size_t best = n;
    double best_gain = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < n; ++c) {
      if (is_medoid[c]) continue;
      double gain = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double current = m == 0 ? 0.0 : nearest[i];
        gain += m == 0 ? -at(i, c) : std::max(0.0, current - at(i, c));
      }
      if (gain > best_gain + 1e-15) {
        best_gain = gain;
        best = c;
      }
    }
    is_medoid[best] = true;
    out.medoids.push_back(best);
    for (std::size_t i = 0; i < n; ++i) nearest[i] = std::min(nearest[i], at(i, best));
  }
  const auto total = [&](const std::vector<std::size_t>& medoids) {
    double cost = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t m : medoids) best = std::min(best, at(i, m));
      cost += best;
    }
    return cost;
  };
  // SWAP: the best improving exchange each round, until none improves.
  double cost = total(out.medoids);
  for (std::size_t swaps = 0; swaps < max_swaps; ++swaps) {
    double best_cost = cost;
    std::size_t best_slot = k, best_item = n;
    std::vector<std::size_t> trial = out.medoids;
    for (std::size_t slot = 0; slot < k; ++slot)
      for (std::size_t c = 0; c < n; ++c) {
        if (is_medoid[c]) continue;
        trial[slot] = c;
        const double tc = total(trial);
        if (tc < best_cost - 1e-12) {
          best_cost = tc;
          best_slot = slot;
          best_item = c;
        }
        trial[slot] = out.medoids[slot];
      }
    if (best_slot == k) break;
    is_medoid[out.medoids[best_slot]] = false;
    is_medoid[best_item] = true;
    out.medoids[best_slot] = best_item;
    cost = best_cost;
  }
  out.cost = cost;
  out.assignment.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t best = 0;
    for (std::size_t m = 1; m < k; ++m)
      if (at(i, out.medoids[m]) < at(i, out.medoids[best])) best = m;
    out.assignment[i] = best;
  }
  return out;
}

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
  std::vector<double> distances(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      distances[i * n + j] = distances[j * n + i] = descriptor_distance(descriptors[i], descriptors[j], options);
  const MedoidsResult medoids = k_medoids(distances, n, k);
  std::vector<InBetweenRef> out;
  for (std::size_t m : medoids.medoids) out.push_back(items[m]);
  std::sort(out.begin(), out.end(),
            [](const InBetweenRef& a, const InBetweenRef& b) { return std::tie(a.path, a.index) < std::tie(b.path, b.index); });
  return out;
}

}  // namespace topomorph
