// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the writer of a blend run (issue 10; README "Blending"): every path of one pair,
// committed through the run mechanism every run kind shares (batch_log.h):
//   DIR/manifest.json   the run's identity: the pair (names, graphs), correspondence, seed, sizes,
//                       parameters, the plan's nodes and ops
//   DIR/batches/*.h5    immutable batch files of encoded BlendRecords, task id = path index
//   DIR/journal.log     commit and publish lines with hashes
//   DIR/blends.h5       the consolidated file, rebuilt from the batches in path order, so its bytes
//                       depend only on the pair, the parameters and the code (any thread / rank count,
//                       any interruption and resume). Layout: result_schema.h "blend runs".
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/graph/correspondence.h"
#include "core/graph/structure_graph.h"
#include "storage/batch_log.h"
#include "storage/blend_record.h"

namespace topomorph::storage {

/// One op of the pair's plan as the store records it.
struct BlendManifestOp {
  std::string kind;                  ///< to_string(BlendOpKind)
  std::vector<std::uint32_t> nodes;  ///< node indices
  bool operator==(const BlendManifestOp&) const = default;
};

/// Everything that identifies a blend run: a run folder only ever holds paths of one manifest.
struct BlendManifest {
  std::string source_name, target_name;
  std::string source_path, target_path;              ///< as given (not part of the identity)
  std::string source_graph_json, target_graph_json;  ///< native graph texts of the inputs
  std::string correspondence_origin;                 ///< "geotopo" or the file it was read from (not part of the identity)
  std::string correspondence_json;                   ///< the correspondence used (schema: result_schema.h, /inputs)
  std::uint64_t seed = 0;
  std::uint32_t paths = 0;           ///< N
  std::uint32_t inbetweens = 0;      ///< b*
  std::uint32_t distinct = 0;        ///< k
  std::string parameters;            ///< every other parameter as canonical `key=value` lines
  std::vector<std::string> nodes;    ///< the plan's augmented node names (in-between part names)
  std::vector<BlendManifestOp> ops;  ///< the plan's ops (order slots name them)
  std::string tool_version;
  /// content_hash over every identity field (inputs, correspondence, seed, sizes, parameters, plan).
  [[nodiscard]] std::string fingerprint() const;
};

/// The manifest.json text of `m`.
[[nodiscard]] std::string format_blend_manifest(const BlendManifest& m);
/// Reads DIR/manifest.json of a blend run. \throw MissingInput when absent; StoreError otherwise
[[nodiscard]] BlendManifest read_blend_manifest(const std::filesystem::path& dir);

/// The correspondence as the store's JSON text (part names of the two graphs).
[[nodiscard]] std::string format_blend_correspondence(const Correspondence& c, const StructureGraph& source,
                                                      const StructureGraph& target);

/// What consolidation adds beyond the records: the ranking and the distinct in-betweens, computed by
/// the caller from the records (rank_paths, select_distinct_inbetweens).
struct BlendSelection {
  std::vector<std::uint32_t> ranking;  ///< every committed path index, best first
  /// The k distinct kept in-betweens as (path index, sample index), ascending.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> distinct;
};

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
  [[nodiscard]] std::uint64_t path_total() const { return log_->task_total(); }
  [[nodiscard]] bool is_committed(std::uint64_t path) const { return log_->is_committed(path); }
  [[nodiscard]] std::uint64_t committed_count() const { return log_->committed_count(); }
  [[nodiscard]] const std::vector<LostBatch>& lost() const { return log_->lost(); }

  /// Writes encoded records (task = path index) as one batch; on return it survives kill -9.
  void commit(std::vector<TaskRecord> records);
  /// Every committed record, decoded, in path order (each checked against its task id).
  [[nodiscard]] std::vector<BlendRecord> records() const;
  /// Writes blends.h5 from every committed batch under a temporary name, then publishes it with its
  /// hash in the journal. \throw IoError, StoreError
  void consolidate(const BlendSelection& selection) const;

 private:
  BlendStore() = default;
  BlendManifest manifest_;
  std::optional<BatchLog> log_;
};

}  // namespace topomorph::storage
