// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a shape descriptor of in-betweens for choosing distinct ones (thesis §4.4.7: geometry
// plus a spectral graph descriptor [117]).
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/graph/structure_graph.h"

namespace topomorph {

/// Two descriptors of one graph:
/// - `d2`: the D2 shape distribution (Osada et al. 2002) of the abstraction: the histogram of the
///   distances between all pairs of sample points, divided by the largest, in 32 bins summing to 1.
///   About 96 samples are spread by extent (a curve's control-polygon length, a sheet's corner
///   parallelogram; 2-12 per curve, 2×2-6×6 per sheet),
///   so it is scale- and rotation-invariant and indifferent to how parts are split.
/// - `spectrum`: the eigenvalues of the contact graph's normalised Laplacian I − D^−½ A D^−½ (values
///   in [0, 2]; isolated parts contribute 0), sorted, resampled to 16 quantiles so graphs of any size
///   compare (the spectral graph dissimilarity of the code's GraphDissimilarity, in quantile form).
struct InBetweenDescriptor {
  std::array<float, 32> d2{};
  std::array<float, 16> spectrum{};
  bool operator==(const InBetweenDescriptor&) const = default;
};

/// Weights of the two parts of the distance.
struct DescriptorOptions {
  double geometry_weight = 0.5;
  double spectral_weight = 0.5;
};

/// The descriptor of a graph. \pre the graph has parts.
[[nodiscard]] InBetweenDescriptor describe_shape(const StructureGraph& graph);

/// What successive describe_shape calls share: the spectrum of the last contact graph described.
/// The in-betweens of one path mostly keep their parts and contacts from one sample to the next, and
/// equal contact graphs have equal spectra, so the eigen-decomposition runs only when it changes.
/// One per thread (blend_path keeps one per path).
class DescriptorCache {
 public:
  DescriptorCache() = default;

 private:
  friend InBetweenDescriptor describe_shape(const StructureGraph& graph, DescriptorCache& cache);
  bool valid_ = false;
  std::size_t parts_ = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_, scratch_;
  std::array<float, 16> spectrum_{};
};

/// describe_shape(graph), the same bytes, reusing the spectrum `cache` holds when the contact graph
/// (part count, pairs of distinct parts in contact) is the one it was computed for.
[[nodiscard]] InBetweenDescriptor describe_shape(const StructureGraph& graph, DescriptorCache& cache);

/// geometry_weight · ½ L1(d2) + spectral_weight · ½ mean |Δ quantile|; each part lies in [0, 1].
[[nodiscard]] double descriptor_distance(const InBetweenDescriptor& a, const InBetweenDescriptor& b,
                                         const DescriptorOptions& options = {});

}  // namespace topomorph
