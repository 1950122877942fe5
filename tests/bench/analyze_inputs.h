// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph bench: the per-pair inputs of the collection analyses on a generated collection (GeoTopo
// over every unordered pair, the baseline over every same-category pair), computed once and cached in
// a small text file outside the repository so the analyses can be iterated on quickly.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/evaluation/ground_truth.h"
#include "core/synthetic/collection.h"

namespace topomorph::bench {

/// One unordered pair (source < target) as the result store would hold it.
struct PairInputs {
  std::uint32_t source = 0;
  std::uint32_t target = 0;
  double energy = 0.0;           ///< the winning search's energy (the thesis' distance)
  double energy_forward = 0.0;   ///< source → target search
  double energy_backward = 0.0;  ///< target → source search
  bool reversed = false;
  std::vector<PartPair> pairs;  ///< (source part, target part), Correspondence::pairs()
  std::vector<PartId> unmatched_source;
  std::vector<PartId> unmatched_target;
};

/// Everything the quality study needs about one seed's collection.
struct CollectionInputs {
  CollectionSpec spec;
  std::vector<CollectionShape> shapes;
  std::vector<PairInputs> geotopo;   ///< every unordered pair, canonical order (0,1), (0,2), ...
  std::vector<PairInputs> baseline;  ///< every same-category unordered pair, canonical order (energies: baseline energy)
  [[nodiscard]] std::size_t geotopo_index(std::size_t i, std::size_t j) const;  ///< i < j
};

/// Generates the collection of `spec` and reads its pair inputs from `cache_dir` when a cache file
/// for the spec is there (checked against the shapes' names and part counts only: after a change of
/// the matchers, pass `fresh`), else computes them (GeoTopo and the baseline with default options,
/// ~3 min for 75 shapes on one core) and writes the cache.
[[nodiscard]] CollectionInputs load_or_compute_inputs(const CollectionSpec& spec, const std::filesystem::path& cache_dir,
                                                      bool fresh, bool verbose);

}  // namespace topomorph::bench
