// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the TopoBlender XML reader, then validation; a graph that parses and validates
// must survive format → parse unchanged in its part count.
#include <cstdlib>
#include <vector>

#include "core/graph/validate.h"
#include "storage/topoblender_xml.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace topomorph;
  fuzz::expect_typed_errors([&] {
    std::vector<ValidationIssue> references;
    const StructureGraph graph = storage::parse_topoblender_xml(fuzz::as_text(data, size), "fuzz.xml", &references);
    const auto issues = validate(graph);
    if (references.empty() && issues.empty()) {
      const StructureGraph again = storage::parse_topoblender_xml(storage::format_topoblender_xml(graph), "again.xml");
      if (again.part_count() != graph.part_count()) std::abort();
    }
  });
  return 0;
}
