// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: topological medoids.
#include "core/collection/medoids.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/errors.h"

namespace topomorph {
namespace {

Medoid medoid_with_fill(const DistanceMatrix& d, const std::vector<std::size_t>& members, double fill) {
  Medoid best;
  best.members = members.size();
  bool have = false;
  for (std::size_t m : members) {
    double sum = 0.0;
    std::size_t missing = 0;
    for (std::size_t j : members) {
      if (j == m) continue;
      const double v = d(m, j);
      if (std::isnan(v)) {
        sum += fill;
        ++missing;
      } else {
        sum += v;
      }
    }
    if (!have || sum < best.distance_sum || (sum == best.distance_sum && m < best.shape)) {
      best.shape = m;
      best.distance_sum = sum;
      best.missing = missing;
      have = true;
    }
  }
  return best;
}

void check_members(const DistanceMatrix& d, const std::vector<std::size_t>& members) {
  TOPOMORPH_CHECK(!members.empty(), "medoid: the set of shapes is empty");
  std::vector<std::size_t> sorted = members;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    if (sorted[k] >= d.size())
      throw InvalidInput("medoid: member " + std::to_string(sorted[k]) + " outside the " + std::to_string(d.size()) + " shapes");
    if (k > 0 && sorted[k] == sorted[k - 1]) throw InvalidInput("medoid: member " + std::to_string(sorted[k]) + " appears twice");
  }
}

// The fill value, looking only at the pairs the sets need when rejecting (so a missing pair outside
// every set is no error).
double fill_for(const DistanceMatrix& d, const std::vector<std::vector<std::size_t>>& sets, MissingDistance policy) {
  bool any_missing = false;
  for (const auto& set : sets)
    for (std::size_t a : set)
      for (std::size_t b : set)
        if (a != b && d.is_missing(a, b)) {
          if (policy == MissingDistance::Reject)
            throw InvalidInput("medoid: pair (" + std::to_string(a) + ", " + std::to_string(b) +
                               ") is missing (MissingDistance::Reject)");
          any_missing = true;
        }
  return any_missing ? missing_fill(d, policy) : 0.0;
}

}  // namespace

Medoid medoid(const DistanceMatrix& d, const std::vector<std::size_t>& members, const MedoidOptions& options) {
  check_members(d, members);
  return medoid_with_fill(d, members, fill_for(d, {members}, options.missing));
}

std::vector<Medoid> group_medoids(const DistanceMatrix& d, const std::vector<std::size_t>& group_of,
                                  const MedoidOptions& options) {
  TOPOMORPH_CHECK(group_of.size() == d.size(),
                  "group_medoids: " + std::to_string(group_of.size()) + " group ids for " + std::to_string(d.size()) + " shapes");
  std::vector<std::vector<std::size_t>> sets;
  for (std::size_t i = 0; i < group_of.size(); ++i) {
    if (group_of[i] == kNoGroup) continue;
    if (group_of[i] >= sets.size()) sets.resize(group_of[i] + 1);
    sets[group_of[i]].push_back(i);
  }
  for (std::size_t g = 0; g < sets.size(); ++g)
    if (sets[g].empty()) throw InvalidInput("group_medoids: group " + std::to_string(g) + " has no member");
  const double fill = fill_for(d, sets, options.missing);
  std::vector<Medoid> out;
  out.reserve(sets.size());
  for (const auto& set : sets) out.push_back(medoid_with_fill(d, set, fill));
  return out;
}

std::vector<LabelMedoid> label_medoids(const DistanceMatrix& d, const std::vector<std::string>& labels,
                                       const MedoidOptions& options) {
  TOPOMORPH_CHECK(labels.size() == d.size(),
                  "label_medoids: " + std::to_string(labels.size()) + " labels for " + std::to_string(d.size()) + " shapes");
  std::vector<std::string> names;
  std::vector<std::size_t> group_of(labels.size(), kNoGroup);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].empty()) continue;
    const auto it = std::find(names.begin(), names.end(), labels[i]);
    group_of[i] = static_cast<std::size_t>(it - names.begin());
    if (it == names.end()) names.push_back(labels[i]);
  }
  const std::vector<Medoid> medoids = group_medoids(d, group_of, options);
  std::vector<LabelMedoid> out;
  for (std::size_t g = 0; g < names.size(); ++g) out.push_back({names[g], medoids[g]});
  return out;
}

}  // namespace topomorph
