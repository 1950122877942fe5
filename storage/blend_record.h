// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a blend run's record of one path of a pair, in the store's terms, and its bytes (the
// same bytes travel in MPI messages and sit in batch files; blends.h5 holds them as tables).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/blend/blend_op.h"
#include "core/blend/blend_path.h"
#include "core/blend/inbetween_descriptor.h"
#include "core/blend/plausibility.h"

namespace topomorph::storage {

/// One kept in-between of a path.
struct BlendInBetweenRecord {
  std::uint32_t index = 0;  ///< sample index along the path (t = (index + 1) / (b* + 1))
  double t = 0.0;
  /// The graph, encode_blend_graph bytes (blend_graph_codec.h; parts named as their nodes):
  /// blend_graph_json(graph) is the native text blends.h5 stores for it.
  std::string graph;
  std::vector<double> local_t;  ///< per augmented node of the pair's plan, its op's local time
  PlausibilityScores scores;    ///< per-filter deviations (units of ℓ) and verdicts
  std::optional<InBetweenDescriptor> descriptor;
  bool operator==(const BlendInBetweenRecord&) const = default;
};

/// One path of one pair.
struct BlendRecord {
  std::uint32_t pair = 0;
  std::uint32_t path = 0;
  std::uint64_t seed = 0;  ///< the path seed
  bool ok = false;
  std::string error;  ///< why the path failed (ok == false)
  BlendOrder order;   ///< slots of op ids of the pair's plan
  std::uint32_t sampled = 0, kept = 0;
  std::uint32_t rejected_global = 0, rejected_group = 0, rejected_contact = 0;
  double score = 0.0;  ///< BlendPath::score
  std::vector<BlendInBetweenRecord> inbetweens;
  bool operator==(const BlendRecord&) const = default;
};

/// The record of a computed path (graphs encoded with encode_blend_graph).
[[nodiscard]] BlendRecord make_blend_record(std::uint32_t pair, const BlendPath& path);
/// The record of a failed path with its message.
[[nodiscard]] BlendRecord failed_blend_record(std::uint32_t pair, std::uint32_t path, std::uint64_t seed, std::string error);

/// Format byte leading every encoded record: 2, in-between graphs as encode_blend_graph bytes.
inline constexpr std::uint8_t kBlendRecordFormat = 2;
/// The format older topomorphs wrote (graphs as native JSON text): still read, never written.
inline constexpr std::uint8_t kBlendRecordFormatText = 1;

/// Little-endian bytes of a record (core/common/byte_codec.h), led by kBlendRecordFormat.
[[nodiscard]] std::string encode_blend_record(const BlendRecord& record);
/// Inverse of encode_blend_record (and reader of format 1, its graph texts parsed and encoded); the
/// graphs stay encoded (decode_blend_graph / blend_graph_json read them).
/// \throw FormatError naming the problem (truncated, unknown format, a damaged graph)
[[nodiscard]] BlendRecord decode_blend_record(std::string_view bytes);
/// decode_blend_record, its FormatError led by `source` (e.g. "RUN/batches/batch-00000003.h5 record 5").
[[nodiscard]] BlendRecord decode_blend_record(std::string_view bytes, std::string_view source);

}  // namespace topomorph::storage
