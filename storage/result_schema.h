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

// ---- blend runs (storage/blend_store.h): RUN/manifest.json, batches/, journal.log, blends.h5 ------
// A blend run holds the paths of a list of pairs (P ≥ 1; `topomorph blend` writes P = 1, `topomorph
// blends RESULTS` writes RESULTS/blends/<RUN>/). Task id of path p of pair q = q · N + p (N paths per
// pair); every table below is ordered by (pair, path, in-between index). No variable-length HDF5
// types: texts are uint8 bytes back to back with uint64 offsets (CSR), names are fixed strings.
inline constexpr const char* kRunBlend = "blend";
inline constexpr int kBlendVersion = 2;
inline constexpr const char* kBlendFormatName = "topomorph-blends";
inline constexpr const char* kBlendsFile = "blends.h5";  ///< the consolidated, deterministic file
inline constexpr const char* kBlendRunsDir = "blends";   ///< RESULTS/blends/<RUN>/: the blend runs of a store
inline constexpr const char* kDefaultBlendRun = "default";
// blends.h5 root attributes (besides kAttrFormat, kAttrVersion, kAttrSeed, kAttrToolVersion,
// kAttrHdf5Version, kAttrParameters, kAttrComplete): the run's size and completeness.
inline constexpr const char* kAttrRunFingerprintRoot = "run_fingerprint";
inline constexpr const char* kAttrBlendPairCount = "pair_count";              ///< P
inline constexpr const char* kAttrPathCount = "path_count";                   ///< N, paths per pair
inline constexpr const char* kAttrInBetweensPerPath = "inbetweens_per_path";  ///< b*
inline constexpr const char* kAttrDistinctK = "distinct_k";                   ///< k per pair
inline constexpr const char* kAttrPathsCommitted = "paths_committed";         ///< of P · N
inline constexpr const char* kAttrPairSelection = "pair_selection";           ///< how the pairs were chosen (text)
// inputs: the S shapes the pairs name (native graph JSON texts as given)
inline constexpr const char* kBlendInputsGroup = "/inputs";
inline constexpr const char* kBlendShapeNames = "/inputs/shape_names";      ///< S fixed strings
inline constexpr const char* kBlendGraphOffsets = "/inputs/graph_offsets";  ///< S+1 uint64 into graph_json
inline constexpr const char* kBlendGraphs = "/inputs/graph_json";           ///< uint8 native graph texts
// pairs: one row per pair q; its correspondence as JSON {"matches": [{"source": [names], "target":
// [names], "split": "none|clone|cut", "pieces": [...]}]}
inline constexpr const char* kBlendPairsGroup = "/pairs";
inline constexpr const char* kBlendPairSource = "/pairs/source";                  ///< P uint32 shape index (/inputs)
inline constexpr const char* kBlendPairTarget = "/pairs/target";                  ///< P uint32 shape index
inline constexpr const char* kBlendPairOrigins = "/pairs/correspondence_origin";  ///< P fixed strings: geotopo, store, a file
inline constexpr const char* kBlendPairErrors = "/pairs/errors";  ///< P fixed strings: why the pair could not be blended, ""
inline constexpr const char* kBlendCorrespondenceOffsets = "/pairs/correspondence_offsets";  ///< P+1 uint64
inline constexpr const char* kBlendCorrespondences = "/pairs/correspondence_json";           ///< uint8 texts
inline constexpr const char* kBlendPairNodeOffsets = "/pairs/node_offsets";                  ///< P+1 uint64 into /plan/node_names
inline constexpr const char* kBlendPairOpOffsets = "/pairs/op_offsets";                      ///< P+1 uint64 into /plan/op_kinds
inline constexpr const char* kBlendPairRankingOffsets = "/pairs/ranking_offsets";            ///< P+1 uint64 into /paths/ranking
inline constexpr const char* kBlendPairDistinctOffsets = "/pairs/distinct_offsets";          ///< P+1 uint64 into distinct_rows
inline constexpr const char* kBlendPairLocalTOffsets = "/pairs/local_t_offsets";  ///< P+1 uint64 into /inbetweens/local_t
// plan: per pair, the augmented node set every in-between is a subset of, and the ops paths order
inline constexpr const char* kBlendPlanGroup = "/plan";
inline constexpr const char* kBlendNodeNames = "/plan/node_names";           ///< fixed strings (= part names in in-betweens)
inline constexpr const char* kBlendOpKinds = "/plan/op_kinds";               ///< fixed strings: morph, split, merge, grow, shrink
inline constexpr const char* kBlendOpNodeOffsets = "/plan/op_node_offsets";  ///< ops+1 uint64 into op_nodes
inline constexpr const char* kBlendOpNodes = "/plan/op_nodes";               ///< uint32 node indices within the pair
// paths: one row per task (row = q · N + p), its order as CSR slots of op ids (ids within the pair)
inline constexpr const char* kBlendPathsGroup = "/paths";
inline constexpr const char* kBlendPathSeed = "/paths/seed";      ///< uint64 path seed
inline constexpr const char* kBlendPathStatus = "/paths/status";  ///< uint8: 0 ok, 1 failed, 2 not committed
inline constexpr std::uint8_t kBlendPathNotCommitted = 2;
inline constexpr const char* kBlendPathScore = "/paths/score";                       ///< float64, 1 = every in-between perfect
inline constexpr const char* kBlendPathRank = "/paths/rank";                         ///< uint32 within the pair, 0 = best
inline constexpr const char* kBlendPathSampled = "/paths/sampled";                   ///< uint32 b* sampled
inline constexpr const char* kBlendPathKept = "/paths/kept";                         ///< uint32 kept by the filters
inline constexpr const char* kBlendPathRejectedGlobal = "/paths/rejected_global";    ///< uint32 in-betweens the filter rejected
inline constexpr const char* kBlendPathRejectedGroup = "/paths/rejected_group";      ///< uint32
inline constexpr const char* kBlendPathRejectedContact = "/paths/rejected_contact";  ///< uint32
inline constexpr const char* kBlendPathErrors = "/paths/errors";                     ///< P·N fixed strings ("" when ok)
inline constexpr const char* kBlendRanking = "/paths/ranking";  ///< per pair (ranking_offsets) path indices, best first
inline constexpr const char* kBlendPathInBetweenOffsets = "/paths/inbetween_offsets";  ///< P·N+1 uint64 into /inbetweens rows
inline constexpr const char* kBlendPathSlotOffsets = "/paths/slot_offsets";            ///< P·N+1 uint64 into slot rows
inline constexpr const char* kBlendSlotOpOffsets = "/paths/slot_op_offsets";           ///< slots+1 uint64 into slot_ops
inline constexpr const char* kBlendSlotOps = "/paths/slot_ops";                        ///< uint32 op ids
// inbetweens: one row per kept in-between, by (pair, path, index)
inline constexpr const char* kBlendInBetweensGroup = "/inbetweens";
inline constexpr const char* kBlendIbPair = "/inbetweens/pair";    ///< uint32
inline constexpr const char* kBlendIbPath = "/inbetweens/path";    ///< uint32
inline constexpr const char* kBlendIbIndex = "/inbetweens/index";  ///< uint32 sample index I along the path
inline constexpr const char* kBlendIbT = "/inbetweens/t";          ///< float64 global time
inline constexpr const char* kBlendIbDeviations =
    "/inbetweens/deviations";  ///< R × 3 float64 (units of ℓ): global, group, contact
inline constexpr const char* kBlendIbFlags =
    "/inbetweens/flags";  ///< uint8: 1 global checked, 2/4/8 global/group/contact rejected
inline constexpr const char* kBlendIbGroupsChecked = "/inbetweens/groups_checked";      ///< uint32
inline constexpr const char* kBlendIbContactsChecked = "/inbetweens/contacts_checked";  ///< uint32
inline constexpr const char* kBlendIbScore = "/inbetweens/score";        ///< float64 min over criteria of 1 / (1 + deviation)
inline constexpr const char* kBlendIbDistinct = "/inbetweens/distinct";  ///< uint8 1 for the k distinct of its pair
/// float64, each row's node local times back to back (its pair's node count per row; local_t_offsets)
inline constexpr const char* kBlendIbLocalT = "/inbetweens/local_t";
inline constexpr const char* kBlendIbGraphOffsets = "/inbetweens/graph_offsets";  ///< R+1 uint64 into graph_json
inline constexpr const char* kBlendIbGraphs = "/inbetweens/graph_json";           ///< uint8 native graph texts back to back
inline constexpr const char* kBlendDistinctRows = "/inbetweens/distinct_rows";    ///< uint64 rows, by (pair, path, index)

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

// ==== the analysis run: RESULTS/analysis/ ========================================================
// `topomorph analyze RESULTS` writes the collection analyses of a store into its sub-folder
// analysis/, a run folder of the BatchLog mechanism (batch_log.h) that commits no batches:
//   analysis/manifest.json   which analyses, every parameter, the all-pairs run it was computed from
//   analysis/analysis.h5     the analyses, written under a temporary name and published (journaled hash)
//   analysis/journal.log     one `publish analysis.h5 BYTES HASH` line per run
//   analysis/batches/        empty (the mechanism's folder)
// A rerun replaces analysis.h5 atomically (rename) and appends its publish line; readers verify the
// file against the last one before HDF5 parses it. analysis.h5 carries manifest.json's text as its
// root attribute `manifest_json`, so the file alone is authoritative: manifest.json is its copy,
// rewritten right after the publish (store check reports a copy left behind by a stopped rerun).

/// Bumped whenever a name, type or meaning of the analysis layout changes (independent of
/// kVersion: results.h5 is untouched by analyses). 1: first release.
inline constexpr int kAnalysisVersion = 1;
inline constexpr const char* kAnalysisFormatName = "topomorph-analysis";
inline constexpr const char* kRunAnalysis = "analysis";
inline constexpr const char* kAnalysisDir = "analysis";      ///< sub-folder of RESULTS/
inline constexpr const char* kAnalysisFile = "analysis.h5";  ///< in RESULTS/analysis/
/// manifest.json keys (and JSON root attribute of analysis.h5): the canonical "key=value" lines of
/// every analysis parameter, sorted by key (storage/run_parameters.h), and the analyses run.
inline constexpr const char* kAnalysisParameters = "parameters";
inline constexpr const char* kAnalysisList = "analyses";
/// Analysis names, as `analyses` lists them (and `topomorph analyze` flags select them).
inline constexpr const char* kAnalysisMedoids = "medoids";        ///< /medoids: set, category and cluster medoids, k-medoids
inline constexpr const char* kAnalysisClusters = "clusters";      ///< /clusters: shape clusters
inline constexpr const char* kAnalysisParts = "parts";            ///< /parts: co-analysis part classes
inline constexpr const char* kAnalysisEmbedding = "embedding";    ///< /embedding: the exploration map
inline constexpr const char* kAnalysisTransitive = "transitive";  ///< /transitive: transitive correspondences

// ---- root attributes of analysis.h5 (besides kAttrFormat, kAttrVersion, kAttrFingerprint,
// kAttrMethod, kAttrSeed, kAttrShapeCount, kAttrPairCount, kAttrToolVersion, kAttrHdf5Version) ----
inline constexpr const char* kAttrAllPairsRun = "allpairs_run_fingerprint";  ///< the store's run (16 hex digits)
/// The journaled hash of the results.h5 the analysis read (empty when it read batches only).
inline constexpr const char* kAttrSourceResultsHash = "source_results_hash";
inline constexpr const char* kAttrSourcePairs = "source_pairs";        ///< committed pairs the analysis saw
inline constexpr const char* kAttrDistanceName = "distance";           ///< collection distance of /distance/matrix
inline constexpr const char* kAttrAnalyses = "analyses";               ///< the analyses run, comma-separated, sorted
inline constexpr const char* kAttrManifestJson = "manifest_json";      ///< manifest.json's text, byte for byte
inline constexpr const char* kAttrCategorySource = "category_source";  ///< none | collection.json | folders
inline constexpr const char* kAttrHasPartLabels = "has_part_labels";   ///< 1 when every shape's .labels were read

// ---- groups and datasets of analysis.h5 ---------------------------------------------------------
/// Index into /categories/names, or kNoCategory.
inline constexpr std::uint32_t kNoCategory = 0xffffffffu;
inline constexpr const char* kAnShapesGroup = "/shapes";
inline constexpr const char* kAnShapeNames = "/shapes/names";        ///< n fixed strings, as results.h5
inline constexpr const char* kAnShapeCategory = "/shapes/category";  ///< n uint32 into /categories/names
inline constexpr const char* kAnCategoriesGroup = "/categories";
inline constexpr const char* kAnCategoryNames = "/categories/names";  ///< C fixed strings, ascending

inline constexpr const char* kAnDistanceGroup = "/distance";  ///< attributes: distance, uncovered_weight, coverage
/// matrix[i][j] = matrix[j][i]: the collection distance of the pair; NaN = not computed or failed; diagonal 0.
inline constexpr const char* kAnDistanceMatrix = "/distance/matrix";
/// uncovered_share[i][j]: share of shape i's structure samples that pair (i, j)'s correspondence leaves
/// without a counterpart (core/collection/uncovered_share.h); NaN = no correspondence; diagonal 0.
inline constexpr const char* kAnUncoveredShare = "/distance/uncovered_share";
inline constexpr const char* kAttrUncoveredWeight = "uncovered_weight";
inline constexpr const char* kAttrCoverage = "coverage";
/// RetrievalRow per (distance, category) when categories are known (0 rows otherwise); attribute k.
inline constexpr const char* kAnRetrievalGroup = "/retrieval";
inline constexpr const char* kAnRetrievalScores = "/retrieval/scores";

inline constexpr const char* kAnMedoidsGroup = "/medoids";
inline constexpr const char* kAnMedoidSets = "/medoids/sets";           ///< MedoidRow: whole set, categories, clusters
inline constexpr const char* kAnKMedoids = "/medoids/k_medoids";        ///< k uint32 shape ids, ascending
inline constexpr const char* kAnKAssignment = "/medoids/k_assignment";  ///< n uint32 into /medoids/k_medoids
inline constexpr const char* kAnClustersGroup = "/clusters";            ///< attributes: count, silhouette, cut
inline constexpr const char* kAnClusterOfShape = "/clusters/cluster";   ///< n uint32, clusters numbered by smallest member
inline constexpr const char* kAnDendrogram = "/clusters/dendrogram";    ///< DendrogramRow × (n − 1), SciPy linkage order
inline constexpr const char* kAnSilhouettes = "/clusters/silhouette_by_count";  ///< SilhouetteRow per cluster count tried
inline constexpr const char* kAnPartsGroup = "/parts";
/// n + 1 uint64: part p of shape s is node shape_offsets[s] + p of /parts/class.
inline constexpr const char* kAnPartShapeOffsets = "/parts/shape_offsets";
inline constexpr const char* kAnPartClass = "/parts/class";             ///< uint32 per (shape, part): its part class
inline constexpr const char* kAnPartSets = "/parts/sets";               ///< PartSetRow per co-analysed set
inline constexpr const char* kAnPartScores = "/parts/scores";           ///< PartScoreRow per category (labels known; else 0 rows)
inline constexpr const char* kAnEmbeddingGroup = "/embedding";          ///< attributes: stress, eigenvalues, edge_threshold, ...
inline constexpr const char* kAnEmbeddingPoints = "/embedding/points";  ///< float64 n × 2, distance units
inline constexpr const char* kAnEmbeddingEdges = "/embedding/edges";    ///< MapEdgeRow, ascending (a, b)
inline constexpr const char* kAnEmbeddingRepresentative = "/embedding/representative";  ///< n uint32
inline constexpr const char* kAnTransitiveGroup = "/transitive";        ///< attributes: counts and the rule's parameters
inline constexpr const char* kAnTransitivePairs = "/transitive/pairs";  ///< TransitiveRow per chosen pair, by (source, target)
inline constexpr const char* kAnTransitiveRowOffsets = "/transitive/row_offsets";  ///< n + 1 uint64: rows of source i
inline constexpr const char* kAnTransitivePaths = "/transitive/path_shapes";       ///< uint32, CSR by row (hops + 1 each)
inline constexpr const char* kAnTransitivePartPairs = "/transitive/part_pairs";    ///< ComposedPairRow, CSR by row
inline constexpr const char* kAnTransitiveScores = "/transitive/scores";  ///< TransitiveScoreRow (labels known; else 0 rows)

/// Kinds of a medoid row.
enum class MedoidSet : std::uint8_t {
  All = 0,       ///< the whole collection; group 0
  Category = 1,  ///< one category; group = category index
  Cluster = 2,   ///< one shape cluster; group = cluster id
};

inline constexpr std::size_t kDistanceNameLength = 16;

#pragma pack(push, 1)
struct RetrievalRow {
  char distance[kDistanceNameLength] = {};  ///< energy | mean-energy | covered
  std::uint32_t category = kNoCategory;     ///< kNoCategory = every query ("all")
  std::uint32_t queries = 0;
  double nearest_accuracy = 0;  ///< share of queries whose nearest other shape has their category (1-NN)
  double precision_at_k = 0;    ///< mean share of the k nearest that have the query's category (P@k)
};
struct MedoidRow {
  std::uint8_t set = 0;     ///< MedoidSet
  std::uint32_t group = 0;  ///< category index or cluster id (0 for the whole set)
  std::uint32_t shape = 0;  ///< the medoid
  std::uint32_t members = 0;
  std::uint32_t missing = 0;  ///< missing pairs inside the sum (counted as the largest finite distance)
  double distance_sum = 0;    ///< Σ over the other members of the distance to the medoid
};
struct DendrogramRow {
  std::uint32_t a = 0, b = 0;  ///< merged clusters (< n: shapes; n + t: merge t), a < b
  double height = 0;           ///< average-linkage distance of the merge
  std::uint32_t size = 0;      ///< shapes in the merged cluster
};
struct SilhouetteRow {
  std::uint32_t count = 0;
  double silhouette = 0;  ///< mean silhouette width of the cut into `count` clusters
};
struct PartSetRow {
  std::uint32_t category = kNoCategory;  ///< the set's category, or kNoCategory for the whole collection
  std::uint32_t shapes = 0;
  std::uint64_t pairs = 0;        ///< pair correspondences added to its part graph
  std::uint64_t part_pairs = 0;   ///< part pairs streamed into it
  std::uint64_t links = 0;        ///< links kept
  std::uint32_t class_begin = 0;  ///< its classes are [class_begin, class_begin + classes)
  std::uint32_t classes = 0;
  std::uint32_t iterations = 0;  ///< Markov clustering iterations
  std::uint8_t converged = 0;
};
struct PartScoreRow {
  std::uint32_t category = kNoCategory;  ///< kNoCategory = the mean row (categories weigh the same)
  std::uint64_t pairs = 0;               ///< unordered same-category shape pairs scored
  double precision = 0;                  ///< coarse precision of the correspondence the classes imply (Table 3.2)
  double recall = 0;
};
struct MapEdgeRow {
  std::uint32_t a = 0, b = 0;  ///< a < b
  double distance = 0;         ///< the pair's collection distance
};
struct TransitiveRow {
  std::uint32_t source = 0, target = 0;  ///< source < target
  std::uint8_t hops = 0;                 ///< bridge path length: path_shapes holds hops + 1 shapes from source to target
  double direct_distance = 0;            ///< the pair's collection distance; NaN = missing
  double cost = 0;                       ///< Σ of the path's collection distances
  std::uint64_t path_begin = 0;          ///< into /transitive/path_shapes
  std::uint64_t part_pair_begin = 0;     ///< into /transitive/part_pairs
  std::uint32_t part_pair_count = 0;
};
struct ComposedPairRow {
  std::uint32_t source_part = 0;  ///< part of the row's source shape
  std::uint32_t target_part = 0;  ///< part of the row's target shape
};
/// Fine precision / recall (thesis §3.6.2) over the same-category pairs of one category (or all of
/// them: kNoCategory), of the direct and of the transitive correspondence.
struct TransitiveScoreRow {
  std::uint32_t category = kNoCategory;
  std::uint32_t pairs = 0;                                       ///< same-category pairs
  std::uint32_t chosen = 0;                                      ///< of which the rule chose the transitive correspondence
  std::uint32_t better = 0;                                      ///< chosen pairs whose fine P + R rose
  std::uint32_t worse = 0;                                       ///< chosen pairs whose fine P + R fell
  double chosen_direct_precision = 0, chosen_direct_recall = 0;  ///< on the chosen pairs, direct
  double chosen_transitive_precision = 0, chosen_transitive_recall = 0;  ///< on the chosen pairs, transitive
  double all_direct_precision = 0, all_direct_recall = 0;                ///< every pair, direct
  double all_chosen_precision = 0, all_chosen_recall = 0;                ///< every pair, the rule's choice
};
#pragma pack(pop)

}  // namespace topomorph::storage::schema
