// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the bytes of pair results inside MPI messages (plain data: exceptions never cross a
// message; a failed pair travels as ok == false with its message).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "storage/result_store.h"

namespace topomorph::scheduler {

/// Little-endian, length-prefixed encoding of a list of results.
[[nodiscard]] std::string encode_results(const std::vector<storage::PairResult>& results);
/// Inverse of encode_results. \throw InvalidInput when the bytes are truncated or malformed
[[nodiscard]] std::vector<storage::PairResult> decode_results(const std::string& bytes);

}  // namespace topomorph::scheduler
