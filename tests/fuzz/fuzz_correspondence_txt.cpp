// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the authors' correspondence.txt reader.
#include "storage/correspondence_txt.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace topomorph;
  fuzz::expect_typed_errors([&] { (void)storage::parse_correspondence_txt(fuzz::as_text(data, size), "fuzz.txt"); });
  return 0;
}
