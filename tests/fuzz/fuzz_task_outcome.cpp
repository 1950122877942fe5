// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the dispatcher's outcome codec (what ranks send rank 0).
#include <cstdlib>

#include "scheduler/task_outcome.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace topomorph;
  fuzz::expect_typed_errors([&] {
    const auto outcomes = scheduler::decode_outcomes(fuzz::as_text(data, size));
    if (scheduler::decode_outcomes(scheduler::encode_outcomes(outcomes)).size() != outcomes.size()) std::abort();
  });
  return 0;
}
