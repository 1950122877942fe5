// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the all-pairs run's record of one unordered pair, in the store's terms, and its bytes
// (the same bytes travel in MPI messages and sit in batch files; results.h5 holds them as tables).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/evaluation/ground_truth.h"
#include "storage/result_schema.h"

namespace topomorph::storage {

/// One computed unordered pair (source < target).
struct PairRecord {
  std::uint32_t source = 0;
  std::uint32_t target = 0;
  bool ok = false;
  std::string error;  ///< why it failed (ok == false)
  bool reversed = false;
  std::uint8_t target_turns = 0;  ///< see schema::PairRow::target_turns
  double energy = std::numeric_limits<double>::quiet_NaN();
  double energy_forward = std::numeric_limits<double>::quiet_NaN();
  double energy_backward = std::numeric_limits<double>::quiet_NaN();
  double deformation = std::numeric_limits<double>::quiet_NaN();
  double connectivity = std::numeric_limits<double>::quiet_NaN();
  double split = std::numeric_limits<double>::quiet_NaN();
  std::vector<schema::PartPairRow> part_pairs;  ///< expanded matches, in match order
  std::vector<schema::UnmatchedRow> unmatched;
  bool operator==(const PairRecord&) const;  ///< field by field; NaN equals NaN
};

/// Little-endian bytes of a record (core/common/byte_codec.h), led by a format byte.
[[nodiscard]] std::string encode_pair_record(const PairRecord& record);
/// Inverse of encode_pair_record. \throw FormatError naming the problem (truncated, unknown format)
[[nodiscard]] PairRecord decode_pair_record(std::string_view bytes);

/// The (part of source, part of target) pairs of a record's correspondence — Correspondence::pairs()
/// of the matches it was stored from: every part pair row with a part on both sides, sorted and
/// unique (a failed pair has none).
[[nodiscard]] std::vector<PartPair> correspondence_pairs(const PairRecord& record);

/// The record of a failed pair with its message.
[[nodiscard]] PairRecord failed_pair_record(std::uint32_t source, std::uint32_t target, std::string error);

}  // namespace topomorph::storage
