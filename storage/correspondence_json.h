// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a predicted correspondence as JSON — what `topomorph correspond --json` prints and what
// collection runs store, one file per ordered pair:
//   {"source": "chair_000", "target": "chair_001", "method": "baseline", "energy": 0.21,
//    "pairs": [["p00", "p03"], ["p01", "p04"]], "unmatched_source": ["p07"], "unmatched_target": [],
//    "seconds": 0.004}
// Part ids are the shape files' part names; pairs are (source part, target part), sorted by source
// then target part index. A method may append its own members after these (GeoTopo: its directed
// energies and terms). A pair the method failed on is stored as
//   {"source", "target", "method", "error": "why", "seconds"}.
#pragma once

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/evaluation/ground_truth.h"
#include "core/graph/structure_graph.h"

namespace topomorph::storage {

struct CorrespondenceDocument {
  std::string source;                                        ///< source shape name
  std::string target;                                        ///< target shape name
  std::string method;                                        ///< "baseline", "geotopo", ...
  double energy = std::numeric_limits<double>::quiet_NaN();  ///< finite unless failed
  std::vector<std::pair<std::string, std::string>> pairs;    ///< (source part, target part) names
  std::vector<std::string> unmatched_source;
  std::vector<std::string> unmatched_target;
  double seconds = 0.0;              ///< wall time of the task
  std::optional<std::string> error;  ///< set when the method failed on this pair (no energy or pairs then)
  /// Method-specific members after the contract ones, in order: (name, the value as JSON text).
  std::vector<std::pair<std::string, std::string>> extra;
  bool operator==(const CorrespondenceDocument&) const = default;
};

/// The JSON text (2-space indented, members in contract order, trailing newline).
/// \throw InvalidInput when an `extra` value is not valid JSON or repeats a contract member.
[[nodiscard]] std::string format_correspondence_json(const CorrespondenceDocument& document);

/// Parses a document; members beyond the contract are kept in `extra`.
/// \throw FormatError naming `name` and the member (e.g. "pairs[3][1]") when malformed.
[[nodiscard]] CorrespondenceDocument parse_correspondence_json(std::string_view text, std::string_view name);

/// \throw MissingInput, FormatError.
[[nodiscard]] CorrespondenceDocument read_correspondence_json(const std::filesystem::path& path);

/// Writes atomically. \throw CannotCreate, IoError.
void write_correspondence_json(const CorrespondenceDocument& document, const std::filesystem::path& path);

/// The document's pairs as part ids of the two shapes, ascending.
/// \throw FormatError naming `name`, the member ("pairs[3][1]", "unmatched_source[0]") and the
/// unknown part, or a shape name ("source" / "target") that differs from the graph's.
[[nodiscard]] std::vector<PartPair> resolve_pairs(const CorrespondenceDocument& document, const StructureGraph& source,
                                                  const StructureGraph& target, std::string_view name);

}  // namespace topomorph::storage
