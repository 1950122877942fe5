// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a synthetic workload for the collection analyses at scale (issue 12: "n up to 10⁴
// shapes"; `topomorph bench analyze`): a distance matrix and a part-correspondence stream of n shapes
// drawn from 12 structural types, with a known answer (each shape's type, each part's latent class).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include "core/collection/distance_matrix.h"
#include "core/evaluation/ground_truth.h"

namespace topomorph {

/// Structural types of the workload: shape i has type i % kScaleTypes.
inline constexpr std::size_t kScaleTypes = 12;
/// Parts of every workload shape; part p has latent class p / 2 (six classes of two parts).
inline constexpr std::size_t kScaleParts = 12;

/// Distances of n shapes: each shape is a point near its type's centre in 6-D (centres uniform in
/// [−1, 1]⁶, offsets normal with σ = 0.15), the distance is the points' Euclidean distance times
/// 1 + 0.1·U[0, 1) (so not exactly Euclidean), and 0.1% of the pairs are missing (NaN). Symmetric.
/// Deterministic in (n, seed). O(n²) time, the n² matrix of memory.
[[nodiscard]] DistanceMatrix scale_distance_matrix(std::size_t n, std::uint64_t seed);

/// Receives one pair (a < b) of the stream: its part pairs (part of a, part of b) and its weight.
using ScaleCorrespondenceSink = std::function<void(std::size_t a, std::size_t b, std::span<const PartPair> pairs, double weight)>;

/// The correspondence of every pair a < b of n shapes, in canonical order, generated pair by pair and
/// never stored: each of the 12 parts of a goes to one of the two parts of its latent class in b
/// (chosen uniformly), or with probability 0.1 to a uniform random part instead. The weight is the
/// shapes' similarity exp(−‖x_a − x_b‖ / 0.5) of the points of scale_distance_matrix. Deterministic in
/// (n, seed); O(n²) time, O(n) memory.
void for_each_scale_correspondence(std::size_t n, std::uint64_t seed, const ScaleCorrespondenceSink& sink);

}  // namespace topomorph
