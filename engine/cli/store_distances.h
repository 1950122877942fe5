// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the per-pair inputs of the collection distances (core/collection/collection_distance.h)
// read from a result store — energies from the pair records, uncovered shares from their part pairs
// and each shape's structure samples — what `analyze` and `store nearest` compute distances from.
#pragma once

#include <cstdint>
#include <vector>

#include "core/collection/collection_distance.h"
#include "core/collection/uncovered_share.h"
#include "core/common/ids.h"
#include "storage/pair_record.h"
#include "storage/store_reader.h"

namespace topomorph::engine {

/// Structure samples of every shape of a store (parsed once from the manifest's graphs), and the
/// distance inputs of its pairs. Immutable after construction.
class StoreDistances {
 public:
  /// \throw StoreError when a stored graph cannot be read
  StoreDistances(const storage::AllPairsManifest& manifest, CoverageRule rule);

  /// The inputs of an ok pair in its stored orientation (source → target); NaN everywhere for a failed one.
  [[nodiscard]] PairDistanceInputs inputs(const storage::PairRecord& record) const;
  /// The distance of shape i to every shape (n values; NaN for pairs not computed or failed, 0 at i),
  /// from row_pairs(i) and a lookup of every pair (j, i), j < i.
  [[nodiscard]] std::vector<double> row(const storage::StoreReader& reader, std::uint32_t i,
                                        const CollectionDistanceOptions& options) const;
  [[nodiscard]] CoverageRule rule() const { return rule_; }

 private:
  std::vector<IdVector<PartId, double>> samples_;
  CoverageRule rule_;
};

/// "balanced" or "parts" (CoverageRule::Balanced / UnmatchedParts).
[[nodiscard]] const char* to_string(CoverageRule rule);

}  // namespace topomorph::engine
