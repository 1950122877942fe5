// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the pair record codec (batch files, MPI messages); what decodes must encode
// back to a record that decodes equal.
#include <cstdlib>

#include "storage/pair_record.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace topomorph;
  fuzz::expect_typed_errors([&] {
    const storage::PairRecord record = storage::decode_pair_record(fuzz::as_text(data, size));
    if (!(storage::decode_pair_record(storage::encode_pair_record(record)) == record)) std::abort();
  });
  return 0;
}
