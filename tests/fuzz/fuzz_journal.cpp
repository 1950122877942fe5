// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the run journal parser (every store open reads it first).
#include "storage/run_journal.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace topomorph;
  fuzz::expect_typed_errors([&] {
    const auto journal = storage::parse_journal(fuzz::as_text(data, size), "fuzz/journal");
    (void)storage::last_publish(journal, "results.h5");
  });
  return 0;
}
