// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: what `blend` (one pair) and `blends` (many pairs of a result store) share — the run
// manifest of a blend run, its pairs' entries, and each pair's ranking and distinct selection.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/blend/blend_plan.h"
#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"
#include "storage/blend_record.h"
#include "storage/blend_store.h"

namespace topomorph::engine {

/// A blend run's manifest without pairs: seed, sizes, tool version and every plan and filter
/// parameter as canonical `key=value` lines.
[[nodiscard]] storage::BlendManifest make_blend_run_manifest(const BlendPlanOptions& plan, std::uint64_t seed, std::size_t paths,
                                                             std::size_t inbetweens, std::size_t distinct);

/// The entry of pair source → target (its shapes added to `m`): the correspondence and, when `plan`
/// is set, its nodes and ops; else `error` says why the pair cannot be blended.
[[nodiscard]] storage::BlendPairManifest make_blend_pair_manifest(storage::BlendManifest& m, const StructureGraph& source,
                                                                  const std::string& source_path, const StructureGraph& target,
                                                                  const std::string& target_path, const Correspondence& c,
                                                                  const std::string& origin, const BlendPlan* plan,
                                                                  std::string error);

/// Ranking (failed paths last) and the k distinct in-betweens of one pair from its committed
/// records (the kept in-betweens carry their descriptors, so nothing is re-described).
[[nodiscard]] storage::BlendSelection select_from_records(const std::vector<storage::BlendRecord>& records, std::size_t k);

}  // namespace topomorph::engine
