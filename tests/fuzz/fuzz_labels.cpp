// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the `.labels` reader, against a fixed four-part graph (p00 … p03).
#include "storage/labels_io.h"
#include "storage/native_graph.h"
#include "tests/fuzz/fuzz_support.h"

namespace {
const topomorph::StructureGraph& graph() {
  static const topomorph::StructureGraph g = topomorph::storage::parse_native_graph(
      R"({"format":"topomorph-graph","version":1,"parts":[
      {"id":"p00","kind":"curve","controls":[2],"points":[[0,0,0],[0,0,1]]},
      {"id":"p01","kind":"curve","controls":[2],"points":[[1,0,0],[1,0,1]]},
      {"id":"p02","kind":"curve","controls":[2],"points":[[0,1,0],[0,1,1]]},
      {"id":"p03","kind":"curve","controls":[2],"points":[[1,1,0],[1,1,1]]}]})",
      "labels-graph.json");
  return g;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace topomorph;
  fuzz::expect_typed_errors([&] { (void)storage::parse_labels(fuzz::as_text(data, size), "fuzz.labels", graph()); });
  return 0;
}
