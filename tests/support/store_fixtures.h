// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: result-store fixtures shared by the store tests (header-only: the support
// library links core only; these tests link storage themselves).
#pragma once

#include <cstdint>
#include <string>

#include "storage/native_graph.h"
#include "storage/result_store.h"
#include "tests/support/graph_builders.h"

namespace topomorph::testing {

/// A run manifest over `shapes` in-code graphs (tables and chairs alternating, named shape0, …),
/// made by tool version "test".
inline storage::RunManifest small_manifest(std::size_t shapes, const std::string& method, std::uint64_t seed,
                                           const std::string& parameters = {}) {
  storage::RunManifest m;
  m.method = method;
  m.seed = seed;
  m.parameters = parameters;
  m.tool_version = "test";
  for (std::size_t i = 0; i < shapes; ++i) {
    StructureGraph g = i % 2 == 0 ? simple_table() : simple_chair();
    g.name = "shape" + std::to_string(i);
    m.shapes.push_back({g.name, "/in/" + g.name + ".json", storage::format_native_graph(g), static_cast<std::uint32_t>(g.part_count())});
  }
  return m;
}

}  // namespace topomorph::testing
