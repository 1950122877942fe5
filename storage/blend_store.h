// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the writer of a blend run (issues 10 and 11; README "Blending"): every path of a list
// of pairs (one for `topomorph blend`, many for `topomorph blends`), committed through the run
// mechanism every run kind shares (batch_log.h):
//   DIR/manifest.json   the run's identity: the shapes (names, graphs), the pairs (correspondence,
//                       the plan's nodes and ops), seed, sizes, parameters
//   DIR/batches/*.h5    immutable batch files of encoded BlendRecords, task id = pair · N + path
//   DIR/journal.log     commit and publish lines with hashes
//   DIR/blends.h5       the consolidated file, rebuilt from the batches in path order, so its bytes
//                       depend only on the pairs, the parameters and the code (any thread / rank count,
//                       any interruption and resume). Layout: result_schema.h "blend runs".
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"
#include "storage/batch_log.h"
#include "storage/blend_record.h"
#include "storage/parallel_for.h"

namespace topomorph::storage {

/// One op of a pair's plan as the store records it.
struct BlendManifestOp {
  std::string kind;                  ///< to_string(BlendOpKind)
  std::vector<std::uint32_t> nodes;  ///< node indices
  bool operator==(const BlendManifestOp&) const = default;
};

/// One input shape of a blend run (pairs name shapes by index, so a shape's graph is kept once).
struct BlendShapeEntry {
  std::string name;
  std::string path;        ///< as given (not part of the identity)
  std::string graph_json;  ///< native graph text
  bool operator==(const BlendShapeEntry&) const = default;
};

/// One pair of a blend run: source → target, its correspondence and its plan.
struct BlendPairManifest {
  std::uint32_t source = 0, target = 0;  ///< indices into BlendManifest::shapes
  std::string correspondence_origin;     ///< "geotopo", "store" or the file it was read from (not part of the identity)
  std::string correspondence_json;       ///< the correspondence used (format_blend_correspondence)
  /// Why the pair cannot be blended (its stored correspondence failed, its plan could not be
  /// prepared): every path of the pair is a failed record with this message. Empty otherwise.
  std::string error;
  std::vector<std::string> nodes;    ///< the plan's augmented node names (in-between part names)
  std::vector<BlendManifestOp> ops;  ///< the plan's ops (order slots name them)
  bool operator==(const BlendPairManifest&) const = default;
};

/// Everything that identifies a blend run: a run folder only ever holds paths of one manifest.
/// Task id of path p of pair q is q · paths + p (workers::blend_task_id).
struct BlendManifest {
  std::vector<BlendShapeEntry> shapes;
  std::vector<BlendPairManifest> pairs;  ///< P ≥ 1
  std::string pair_selection;            ///< how the pairs were chosen, for people (not part of the identity)
  std::uint64_t seed = 0;
  std::uint32_t paths = 0;       ///< N per pair
  std::uint32_t inbetweens = 0;  ///< b*
  std::uint32_t distinct = 0;    ///< k per pair
  std::string parameters;        ///< every other parameter as canonical `key=value` lines
  std::string tool_version;
  /// content_hash over every identity field (shapes, pairs with correspondences and plans, seed,
  /// sizes, parameters).
  [[nodiscard]] std::string fingerprint() const;
  [[nodiscard]] std::uint64_t task_total() const { return static_cast<std::uint64_t>(pairs.size()) * paths; }
  [[nodiscard]] const std::string& source_name(std::size_t pair) const { return shapes[pairs[pair].source].name; }
  [[nodiscard]] const std::string& target_name(std::size_t pair) const { return shapes[pairs[pair].target].name; }
  /// Index of the shape called `name`, appended (with `path` and `graph_json`) when new.
  std::uint32_t add_shape(const std::string& name, const std::string& path, const std::string& graph_json);
};

/// The manifest.json text of `m`.
[[nodiscard]] std::string format_blend_manifest(const BlendManifest& m);
/// Reads DIR/manifest.json of a blend run. \throw MissingInput when absent; StoreError otherwise
[[nodiscard]] BlendManifest read_blend_manifest(const std::filesystem::path& dir);

/// The correspondence as the store's JSON text (part names of the two graphs).
[[nodiscard]] std::string format_blend_correspondence(const Correspondence& c, const StructureGraph& source,
                                                      const StructureGraph& target);

/// Inverse of format_blend_correspondence: the matches by part names of `source` and `target`.
/// \throw FormatError naming `name` for malformed text; NotFound naming the shape and the part
[[nodiscard]] Correspondence parse_blend_correspondence(std::string_view text, const StructureGraph& source,
                                                        const StructureGraph& target, std::string_view name);

/// What consolidation adds beyond the records of one pair: the ranking and the distinct in-betweens,
/// computed by the caller from the pair's records (rank_paths, select_distinct_inbetweens).
struct BlendSelection {
  std::vector<std::uint32_t> ranking;  ///< every committed path index of the pair, best first
  /// The k distinct kept in-betweens as (path index, sample index), ascending.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> distinct;
};

/// Computes the selection of pair `pair` from its committed records (in path order; none for a pair
/// with no committed path).
using BlendSelector = std::function<BlendSelection(std::uint32_t pair, const std::vector<BlendRecord>& records)>;

/// The single writer of a blend run (MPI rank 0 or the only process). One thread at a time.
class BlendStore {
 public:
  /// Opens `dir` for the run of `manifest`. A new or empty folder becomes a new run; an existing one
  /// is continued only with `resume` and only for the same fingerprint (else StoreError naming the
  /// difference). On resume, missing or damaged batches are set aside and recomputed (lost()).
  /// \throw StoreError, CannotCreate
  [[nodiscard]] static BlendStore open(const std::filesystem::path& dir, BlendManifest manifest, bool resume);

  [[nodiscard]] const BlendManifest& manifest() const { return manifest_; }
  [[nodiscard]] const std::filesystem::path& dir() const { return log_->dir(); }
  /// P · N tasks.
  [[nodiscard]] std::uint64_t task_total() const { return log_->task_total(); }
  [[nodiscard]] bool is_committed(std::uint64_t task) const { return log_->is_committed(task); }
  [[nodiscard]] std::uint64_t committed_count() const { return log_->committed_count(); }
  [[nodiscard]] const std::vector<LostBatch>& lost() const { return log_->lost(); }

  /// Writes encoded records (task = pair · N + path) as one batch; on return it survives kill -9.
  void commit(std::vector<TaskRecord> records);
  /// Every committed record, decoded, in task order (each checked against its task id).
  [[nodiscard]] std::vector<BlendRecord> records() const;
  /// Calls `visit` once per pair, in pair order, with its committed records in path order (memory:
  /// one pair's records at a time).
  void for_each_pair(const std::function<void(std::uint32_t pair, const std::vector<BlendRecord>& records)>& visit) const;
  /// Writes blends.h5 from every committed batch under a temporary name, then publishes it with its
  /// hash in the journal; `select` gives each pair's ranking and distinct in-betweens. Two passes
  /// over the records (the first: path columns, selections and column sizes; the second: the
  /// in-between columns streamed chunk by chunk), so memory is the path columns plus one pair's
  /// records, never the run's in-betweens.
  /// \throw IoError, StoreError
  /// `parallel` (empty: this thread) runs the selections of a few pairs at a time (so `select`
  /// may be called concurrently for different pairs; it is given records whose in-betweens carry
  /// their graph bytes only when they have no descriptor) and writes and deflates the in-between graph texts
  /// a few chunks at a time; blends.h5 has the same bytes whatever `parallel` is.
  void consolidate(const BlendSelector& select, const ParallelFor& parallel = {}) const;

 private:
  BlendStore() = default;
  /// for_each_pair, handing over each pair's records (the visitor may move them away).
  void visit_pairs(const std::function<void(std::uint32_t pair, std::vector<BlendRecord>& records)>& visit) const;
  BlendManifest manifest_;
  std::optional<BatchLog> log_;
};

}  // namespace topomorph::storage
