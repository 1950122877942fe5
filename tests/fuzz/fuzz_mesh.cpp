// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the mesh readers (OBJ whole and by groups, PLY ASCII/binary, OFF); the first
// byte picks the format so one corpus covers all three.
#include "core/graph/validate.h"
#include "storage/obj_io.h"
#include "storage/off_io.h"
#include "storage/ply_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace topomorph;
  if (size == 0) return 0;
  const std::string_view text = fuzz::as_text(data + 1, size - 1);
  fuzz::expect_typed_errors([&] {
    switch (data[0] % 4) {
      case 0:
        (void)storage::parse_obj(text, "fuzz.obj");
        break;
      case 1:
        (void)storage::parse_obj_parts(text, "fuzz.obj", "fuzz");
        break;
      case 2:
        (void)storage::parse_ply_parts(text, "fuzz.ply", "fuzz");
        break;
      default:
        (void)storage::parse_off(text, "fuzz.off");
        break;
    }
  });
  return 0;
}
