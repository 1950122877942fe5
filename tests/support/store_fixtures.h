// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: result-store fixtures shared by the store tests (header-only: the support
// library links core only; these tests link storage themselves).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "storage/allpairs_manifest.h"
#include "storage/native_graph.h"
#include "storage/pair_record.h"
#include "tests/support/graph_builders.h"

namespace topomorph::testing {

/// A run manifest over `shapes` in-code graphs (tables and chairs alternating, named shape0, …),
/// made by tool version "test".
inline storage::AllPairsManifest small_manifest(std::size_t shapes, const std::string& method, std::uint64_t seed,
                                                const std::string& parameters = {}) {
  storage::AllPairsManifest m;
  m.method = method;
  m.seed = seed;
  m.parameters = parameters;
  m.tool_version = "test";
  for (std::size_t i = 0; i < shapes; ++i) {
    StructureGraph g = i % 2 == 0 ? simple_table() : simple_chair();
    g.name = "shape" + std::to_string(i);
    m.shapes.push_back(
        {g.name, "/in/" + g.name + ".json", storage::format_native_graph(g), static_cast<std::uint32_t>(g.part_count())});
  }
  return m;
}

/// A deterministic record of pair (i, j): pairs with (i + j) % 5 == 4 failed; the others have
/// distinct energies, three part pairs and one unmatched part.
inline storage::PairRecord fixture_pair(std::uint32_t i, std::uint32_t j) {
  storage::PairRecord r;
  r.source = i;
  r.target = j;
  r.ok = (i + j) % 5 != 4;
  if (!r.ok) {
    r.error = "pair failed on purpose";
    return r;
  }
  r.energy_forward = 0.1 * i + 0.01 * j;
  r.energy_backward = 0.1 * j + 0.01 * i;
  r.energy = std::min(r.energy_forward, r.energy_backward);
  r.reversed = r.energy_backward < r.energy_forward;
  r.deformation = 0.5;
  r.connectivity = 0.25;
  r.split = 0.0;
  for (std::uint32_t k = 0; k < 3; ++k)
    r.part_pairs.push_back(
        {k, k, k + 1, static_cast<std::uint8_t>(storage::schema::MatchKind::OneToOne), 0, 0, storage::schema::kNoPiece});
  r.unmatched.push_back({1, 4});
  return r;
}

/// fixture_pair of every pair of n shapes, in canonical order.
inline std::vector<storage::PairRecord> fixture_pairs(std::uint32_t n) {
  std::vector<storage::PairRecord> out;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) out.push_back(fixture_pair(i, j));
  return out;
}

}  // namespace topomorph::testing
