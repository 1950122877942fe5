// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: reading a blend run's blends.h5 (what `topomorph mesh DIR --pair A B --path P --index I`
// and the gRPC service call). The file is verified against its journaled hash before it is parsed.
// A run holds one pair (`topomorph blend`) or many (`topomorph blends`); a BlendReader is a view of
// ONE pair of it, and list_blend_pairs() lists them all.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/blend/blend_op.h"
#include "core/blend/plausibility.h"
#include "core/graph/structure_graph.h"

namespace topomorph::storage {

/// One path as stored.
struct BlendPathInfo {
  std::uint32_t path = 0;
  std::uint64_t seed = 0;
  bool ok = false;
  std::string error;
  double score = 0.0;
  std::uint32_t rank = 0;  ///< 0 = best (0xffffffff for a path not committed)
  std::uint32_t sampled = 0, kept = 0;
  std::uint32_t rejected_global = 0, rejected_group = 0, rejected_contact = 0;
  BlendOrder order;
};

/// One kept in-between as stored (its graph is read on demand).
struct BlendInBetweenInfo {
  std::uint32_t path = 0;
  std::uint32_t index = 0;  ///< sample index along the path
  double t = 0.0;
  PlausibilityScores scores;
  bool distinct = false;        ///< among the pair's k distinct in-betweens
  std::vector<double> local_t;  ///< per plan node (node_names()), its op's local time
};

/// One pair of a blend run as listed.
struct BlendPairSummary {
  std::uint32_t pair = 0;  ///< index in the run
  std::string source, target;
  std::uint32_t paths = 0;      ///< N
  std::uint32_t committed = 0;  ///< paths committed (ok or failed)
  std::uint32_t failed = 0;     ///< committed paths that failed
  std::uint64_t kept = 0;       ///< kept in-betweens over all its paths
  std::string error;            ///< why the pair could not be blended ("" when it could)
};

/// Every pair of the blend run in DIR, in run order, after the same verification as
/// BlendReader::open. \throw MissingInput, StoreError as BlendReader::open
[[nodiscard]] std::vector<BlendPairSummary> list_blend_pairs(const std::filesystem::path& dir);

/// One pair of a blend run's consolidated file. Not thread-safe; callers serialise.
class BlendReader {
 public:
  /// Opens DIR/blends.h5 after checking it against the journal's publish line, as the view of its
  /// only pair. \throw MissingInput when DIR holds no blends.h5; StoreError when it is damaged or not
  /// a blend file; InvalidInput when the run holds several pairs (naming how many and how to pick one)
  [[nodiscard]] static BlendReader open(const std::filesystem::path& dir);
  /// The same, as the view of the pair blending shape `source` into shape `target` (by name).
  /// \throw NotFound naming the pair and the run when it holds no such pair
  [[nodiscard]] static BlendReader open(const std::filesystem::path& dir, const std::string& source, const std::string& target);

  /// The pair's index in its run, and the run's pair count.
  [[nodiscard]] std::uint32_t pair_index() const { return pair_; }
  [[nodiscard]] std::uint32_t pair_count() const { return pair_count_; }
  /// Why the pair could not be blended (every path failed with it), "" when it could.
  [[nodiscard]] const std::string& pair_error() const { return pair_error_; }

  [[nodiscard]] const std::string& source_name() const { return source_name_; }
  [[nodiscard]] const std::string& target_name() const { return target_name_; }
  [[nodiscard]] std::uint64_t seed() const { return seed_; }
  [[nodiscard]] std::uint32_t inbetweens_per_path() const { return inbetweens_per_path_; }
  [[nodiscard]] bool complete() const { return complete_; }
  [[nodiscard]] const std::vector<std::string>& node_names() const { return node_names_; }
  /// Every path of the pair by index (paths not committed have ok false and error "not computed").
  [[nodiscard]] const std::vector<BlendPathInfo>& paths() const { return paths_; }
  /// Path indices, best first.
  [[nodiscard]] const std::vector<std::uint32_t>& ranking() const { return ranking_; }

  /// Throws NotFound unless the run blends shape `source` into shape `target` (by name).
  void check_pair(const std::string& source, const std::string& target) const;
  /// The kept in-betweens of path `path`, by index. \throw NotFound naming the path and the range
  [[nodiscard]] std::vector<BlendInBetweenInfo> inbetweens(std::uint32_t path) const;
  /// The pair's k distinct in-betweens, by (path, index).
  [[nodiscard]] std::vector<BlendInBetweenInfo> distinct() const;
  /// In-between `index` of path `path`: its graph. \throw NotFound naming the path, the index and
  /// the kept indices of that path (an index the filters rejected is not stored)
  [[nodiscard]] StructureGraph read_inbetween(std::uint32_t path, std::uint32_t index) const;
  /// Its facts (as inbetweens()), by the same lookup. \throw NotFound
  [[nodiscard]] BlendInBetweenInfo inbetween_info(std::uint32_t path, std::uint32_t index) const;
  /// The pair's correspondence as stored (format_blend_correspondence JSON).
  [[nodiscard]] std::string correspondence_json() const;
  /// The inputs as stored (native graphs).
  [[nodiscard]] StructureGraph read_source() const;
  [[nodiscard]] StructureGraph read_target() const;

 private:
  BlendReader() = default;
  /// `source` empty: the only pair.
  [[nodiscard]] static BlendReader open_pair(const std::filesystem::path& dir, const std::string* source,
                                             const std::string* target);
  [[nodiscard]] std::uint64_t row_of(std::uint32_t path, std::uint32_t index) const;
  [[nodiscard]] BlendInBetweenInfo info_at(std::uint64_t row) const;
  std::filesystem::path file_;
  std::uint32_t pair_ = 0, pair_count_ = 0;
  std::string pair_error_;
  std::uint64_t first_row_ = 0;  ///< file row of the pair's first in-between
  std::uint64_t correspondence_begin_ = 0, correspondence_end_ = 0;
  std::uint64_t source_graph_begin_ = 0, source_graph_end_ = 0, target_graph_begin_ = 0, target_graph_end_ = 0;
  std::string source_name_, target_name_;
  std::uint64_t seed_ = 0;
  std::uint32_t inbetweens_per_path_ = 0;
  bool complete_ = false;
  std::vector<std::string> node_names_;
  std::vector<BlendPathInfo> paths_;
  std::vector<std::uint32_t> ranking_;
  std::vector<std::uint64_t> ib_offsets_;  ///< per path of the pair, rows relative to first_row_
  std::vector<std::uint32_t> ib_path_, ib_index_, groups_checked_, contacts_checked_;
  std::vector<double> ib_t_, deviations_, local_t_;
  std::vector<std::uint8_t> flags_, distinct_;
  std::vector<std::uint64_t> graph_offsets_;  ///< the pair's rows + 1, byte offsets in the file
};

}  // namespace topomorph::storage
