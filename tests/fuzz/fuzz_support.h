// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph fuzzing: what every libFuzzer target shares. A reader may reject its input only with a
// topomorph::Error (the typed errors of core/common/errors.h); anything else escaping — another
// exception type, a crash, a sanitizer report, a hang — is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/common/errors.h"

namespace topomorph::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Runs `body`; a typed rejection is the expected outcome for bad bytes.
template <typename Body>
void expect_typed_errors(Body&& body) {
  try {
    body();
  } catch (const topomorph::Error&) {
  }
}

}  // namespace topomorph::fuzz
