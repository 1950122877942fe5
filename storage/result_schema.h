// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: every layout constant of the HDF5 result store, defined once (README, "Result store").
#pragma once

#include <cstddef>
#include <cstdint>

namespace topomorph::storage::schema {

/// Bumped whenever a name, type or meaning below changes; readers refuse other versions, naming
/// both (a store of another version is never written to; README "Result store" says what to do).
///   1: first release.
///   2: batch files of every run kind hold encoded records (/task_ids, /record_offsets, /records);
///      part pair rows gained origin, split and piece; pair rows gained target_turns; the journal
///      gained `publish` lines (the hash of each consolidated file); manifest.json gained run_kind.
inline constexpr int kVersion = 2;
inline constexpr const char* kFormatName = "topomorph-results";
inline constexpr const char* kBatchFormatName = "topomorph-batch";

// ---- run kinds -----------------------------------------------------------------------------------
/// Every run folder's manifest.json and batch files name their kind.
inline constexpr const char* kRunAllPairs = "allpairs";

// ---- files inside a store folder RESULTS/ ------------------------------------------------------
inline constexpr const char* kManifestFile = "manifest.json";  ///< run identity, written once
inline constexpr const char* kJournalFile = "journal.log";     ///< one line per committed batch
inline constexpr const char* kBatchDir = "batches";            ///< immutable batch-NNNNNNNN.h5
inline constexpr const char* kBatchPrefix = "batch-";
inline constexpr const char* kResultsFile = "results.h5";  ///< the consolidated, deterministic file
inline constexpr const char* kTimingFile = "timing.h5";    ///< wall-clock figures, never compared
inline constexpr const char* kJournalCommit = "commit";    ///< journal line: commit SEQ FILE RECORDS HASH
inline constexpr const char* kJournalPublish = "publish";  ///< journal line: publish FILE BYTES HASH

// ---- root attributes of results.h5 and of every batch file -------------------------------------
inline constexpr const char* kAttrFormat = "format";
inline constexpr const char* kAttrVersion = "schema_version";
inline constexpr const char* kAttrFingerprint = "collection_fingerprint";  ///< 16 hex digits
inline constexpr const char* kAttrMethod = "method";                       ///< geotopo | baseline
inline constexpr const char* kAttrSeed = "seed";                           ///< uint64 run seed
inline constexpr const char* kAttrShapeCount = "shape_count";
inline constexpr const char* kAttrPairCount = "pair_count";  ///< n(n-1)/2
inline constexpr const char* kAttrPairsCommitted = "pairs_committed";
inline constexpr const char* kAttrComplete = "complete";  ///< 1 when every pair is in
/// JSON object {"method", "seed", "parameters": [the manifest's "key=value" strings]}.
inline constexpr const char* kAttrParameters = "parameters_json";
/// manifest.json key of the matcher parameters: canonical "key=value" strings sorted by key
/// (workers::describe_parameters). A resume requires an equal array.
inline constexpr const char* kManifestParameters = "parameters";
inline constexpr const char* kAttrToolVersion = "topomorph_version";
inline constexpr const char* kAttrHdf5Version = "hdf5_version";

// ---- groups and datasets -----------------------------------------------------------------------
inline constexpr const char* kShapesGroup = "/shapes";
inline constexpr const char* kShapeNames = "/shapes/names";                 ///< n fixed strings
inline constexpr const char* kShapePaths = "/shapes/source_paths";          ///< n fixed strings, as given
inline constexpr const char* kShapePartCounts = "/shapes/part_counts";      ///< n uint32
inline constexpr const char* kShapeGraphBytes = "/shapes/graph_json";       ///< uint8, native JSON texts
inline constexpr const char* kShapeGraphOffsets = "/shapes/graph_offsets";  ///< n+1 uint64 into graph_json
inline constexpr const char* kSkippedGroup = "/skipped";
inline constexpr const char* kSkippedPaths = "/skipped/paths";  ///< files left out by --skip-bad
inline constexpr const char* kSkippedReasons = "/skipped/reasons";

inline constexpr const char* kMatricesGroup = "/matrices";
/// directed_energy[i][j]: energy of the search that maps shape i onto shape j; NaN = not computed.
inline constexpr const char* kDirectedEnergy = "/matrices/directed_energy";
/// distance[i][j] = distance[j][i]: the pair's correspondence distance; NaN = not computed.
inline constexpr const char* kDistance = "/matrices/distance";

inline constexpr const char* kCorrGroup = "/correspondences";
inline constexpr const char* kCorrPairs = "/correspondences/pairs";             ///< PairRow per pair, sorted by (i, j)
inline constexpr const char* kCorrRowOffsets = "/correspondences/row_offsets";  ///< n+1 uint64: rows of source i
inline constexpr const char* kCorrPartPairs = "/correspondences/part_pairs";    ///< PartPairRow, CSR by pair
inline constexpr const char* kCorrUnmatched = "/correspondences/unmatched";     ///< UnmatchedRow, CSR by pair
inline constexpr const char* kCorrErrors = "/correspondences/errors";           ///< ErrorRow per failed pair

// ---- batch files (every run kind) -----------------------------------------------------------------
// batches/batch-NNNNNNNN.h5 holds the encoded records of r tasks (storage/batch_file.h): the record
// bytes are the run kind's codec (e.g. storage/pair_record.h), the same bytes an MPI worker sent.
inline constexpr const char* kBatchTasks = "/task_ids";                ///< r uint64, ascending
inline constexpr const char* kBatchRecordOffsets = "/record_offsets";  ///< r+1 uint64 into /records
inline constexpr const char* kBatchRecords = "/records";               ///< uint8, the records back to back
inline constexpr const char* kBatchSeconds = "/seconds";               ///< r float64 wall seconds (never compared)
inline constexpr const char* kAttrRunKind = "run_kind";
inline constexpr const char* kAttrRunFingerprint = "run_fingerprint";  ///< the run's identity (16 hex digits)
inline constexpr const char* kAttrBatchSeq = "batch";

// timing.h5
inline constexpr const char* kTimingSeconds = "/pair_seconds";  ///< per pair, same row order as pairs
inline constexpr const char* kAttrWallSeconds = "wall_seconds";
inline constexpr const char* kAttrRanks = "ranks";
inline constexpr const char* kAttrThreads = "threads_per_rank";

// ---- chunking and compression -------------------------------------------------------------------
inline constexpr std::size_t kMatrixChunk = 256;      ///< square chunks of 256 × 256 doubles (512 KiB)
inline constexpr std::size_t kTableChunkRows = 4096;  ///< rows per chunk of every compound table
inline constexpr unsigned kDeflateLevel = 4;
inline constexpr std::size_t kNameLength = 128;   ///< fixed string length of shape names
inline constexpr std::size_t kPathLength = 1024;  ///< fixed string length of paths
inline constexpr std::size_t kErrorLength = 512;  ///< fixed string length of messages

// ---- row types (packed; field order is the on-disk order) ---------------------------------------
enum class PairStatus : std::uint8_t { Ok = 0, Failed = 1 };

/// Match kinds of a part pair row.
enum class MatchKind : std::uint8_t {
  OneToOne = 0,    ///< 1 source part ↔ 1 target part
  Split = 1,       ///< 1 source part ↔ m > 1 target parts
  Merge = 2,       ///< k > 1 source parts ↔ 1 target part
  ManyToMany = 3,  ///< k > 1 ↔ m > 1
  ToNothing = 4,   ///< a match with an empty side; the missing part id is kNoPart
};
inline constexpr std::uint32_t kNoPart = 0xffffffffu;

#pragma pack(push, 1)
struct PairRow {
  std::uint32_t source = 0;   ///< shape i (i < j)
  std::uint32_t target = 0;   ///< shape j
  std::uint8_t status = 0;    ///< PairStatus
  std::uint8_t reversed = 0;  ///< 1 when the target → source search won
  /// Quarter turns (0-3, counter-clockwise about +z through the bottom centre of shape j's box)
  /// that align shape j with shape i in the winning search (GeoTopo's turn trials; 0 for baseline).
  std::uint8_t target_turns = 0;
  double energy = 0;           ///< the pair's distance
  double energy_forward = 0;   ///< search i → j
  double energy_backward = 0;  ///< search j → i
  double deformation = 0;      ///< winning search's Ed
  double connectivity = 0;     ///< Ec
  double split = 0;            ///< Es
  std::uint64_t part_pair_begin = 0;
  std::uint32_t part_pair_count = 0;
  std::uint64_t unmatched_begin = 0;
  std::uint32_t unmatched_count = 0;
};
struct PartPairRow {
  std::uint32_t match = 0;        ///< index of the PartMatch inside its pair
  std::uint32_t source_part = 0;  ///< part index in shape i, or kNoPart
  std::uint32_t target_part = 0;  ///< part index in shape j, or kNoPart
  std::uint8_t kind = 0;          ///< MatchKind
  std::uint8_t origin = 0;        ///< MatchOrigin (core/graph/correspondence.h): 0 search, 1 coverage, 2 expansion, 3 given
  std::uint8_t split = 0;         ///< SplitForm of the match: 0 none, 1 clone, 2 cut
  /// Cut: the piece (0-based along u) of the match's single part that this row's part of the many
  /// side received; kNoPiece otherwise.
  std::uint16_t piece = 0xffff;
};
inline constexpr std::uint16_t kNoPiece = 0xffff;
struct UnmatchedRow {
  std::uint8_t side = 0;  ///< 0 = part of shape i, 1 = part of shape j
  std::uint32_t part = 0;
};
struct ErrorRow {
  std::uint64_t pair_row = 0;  ///< row in /correspondences/pairs
  char message[kErrorLength] = {};
};
#pragma pack(pop)

}  // namespace topomorph::storage::schema
