// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the topomorph.v1 QueryService over one result store (design in query_service.h).
#include "engine/service/query_service.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/blend/inbetween.h"
#include "core/collection/nearest_shapes.h"
#include "core/common/errors.h"
#include "core/common/pair_index.h"
#include "engine/cli/store_distances.h"
#include "engine/service/blend_runs.h"
#include "engine/service/fifo_gate.h"
#include "engine/service/live_blends.h"
#include "storage/analysis_store.h"
#include "storage/native_graph.h"
#include "storage/obj_io.h"
#include "storage/ply_io.h"
#include "storage/result_schema.h"
#include "storage/run_parameters.h"
#include "storage/shape_io.h"
#include "storage/store_reader.h"

namespace topomorph::engine {
namespace fs = std::filesystem;

bool equal_in_constant_time(std::string_view presented, std::string_view expected) {
  // Every byte of `presented` is compared against the expected byte at the same place (or a
  // zero past its end), so the time depends on the presented length only.
  unsigned diff = presented.size() == expected.size() ? 0u : 1u;
  for (std::size_t k = 0; k < presented.size(); ++k) {
    const unsigned char want = k < expected.size() ? static_cast<unsigned char>(expected[k]) : 0u;
    diff |= static_cast<unsigned char>(presented[k]) ^ want;
  }
  volatile unsigned sink = diff;
  return sink == 0u;
}

namespace {

/// A status chosen on purpose inside an RPC (the single place of mapping is status_of).
struct RpcError {
  grpc::StatusCode code;
  std::string message;
};

[[noreturn]] void fail(grpc::StatusCode code, std::string message) { throw RpcError{code, std::move(message)}; }

constexpr const char* kAnalysisMissing = "collection analyses: this store has none (run `topomorph analyze RESULTS`)";
constexpr const char* kBlendMissing =
    "blending results: this store has no blend runs (run `topomorph blends RESULTS`, or `topomorph blend SRC TGT --out "
    "RESULTS/blends/NAME`)";

/// What the service knows about one shape, built once from the manifest.
struct ShapeInfo {
  std::string name;
  std::uint32_t part_count = 0;
  std::vector<std::string> part_names;
  std::uint32_t curves = 0;
  std::uint32_t contacts = 0;
  std::uint32_t groups = 0;
};

/// Committed pair records by canonical pair index, in 64 independently locked shards.
class RecordCache {
 public:
  explicit RecordCache(std::size_t budget_bytes) : shard_budget_(std::max<std::size_t>(budget_bytes / kShards, 4096)) {}

  [[nodiscard]] std::shared_ptr<const storage::PairRecord> find(std::uint64_t key) const {
    const Shard& s = shards_[key % kShards];
    std::lock_guard lock(s.mutex);
    const auto it = s.records.find(key);
    return it == s.records.end() ? nullptr : it->second;
  }

  void insert(std::uint64_t key, std::shared_ptr<const storage::PairRecord> record) {
    Shard& s = shards_[key % kShards];
    const std::size_t bytes = footprint(*record);
    std::lock_guard lock(s.mutex);
    if (!s.records.emplace(key, std::move(record)).second) return;
    s.bytes += bytes;
    // Over budget: drop entries other than the new one (any order; a dropped record is re-read).
    for (auto it = s.records.begin(); s.bytes > shard_budget_ && it != s.records.end();) {
      if (it->first == key) {
        ++it;
        continue;
      }
      s.bytes -= footprint(*it->second);
      it = s.records.erase(it);
    }
  }

 private:
  static constexpr std::size_t kShards = 64;
  static std::size_t footprint(const storage::PairRecord& r) {
    return sizeof(r) + 64 + r.error.size() + r.part_pairs.size() * sizeof(storage::schema::PartPairRow) +
           r.unmatched.size() * sizeof(storage::schema::UnmatchedRow);
  }
  struct Shard {
    mutable std::mutex mutex;
    std::unordered_map<std::uint64_t, std::shared_ptr<const storage::PairRecord>> records;
    std::size_t bytes = 0;
  };
  std::size_t shard_budget_;
  std::array<Shard, kShards> shards_;
};

/// Rows of a collection distance by (shape, kind, λ), each valid for the committed pair count it
/// was computed at; 64 independently locked shards.
class RowCache {
 public:
  [[nodiscard]] std::shared_ptr<const std::vector<double>> find(std::uint32_t shape, const CollectionDistanceOptions& d,
                                                                std::uint64_t committed) const {
    const Shard& s = shards_[shape % kShards];
    std::lock_guard lock(s.mutex);
    const auto it = s.rows.find(key(shape, d));
    if (it == s.rows.end() || it->second.committed != committed || it->second.weight != d.uncovered_weight) return nullptr;
    return it->second.row;
  }
  void insert(std::uint32_t shape, const CollectionDistanceOptions& d, std::uint64_t committed,
              std::shared_ptr<const std::vector<double>> row) {
    Shard& s = shards_[shape % kShards];
    std::lock_guard lock(s.mutex);
    s.rows[key(shape, d)] = Entry{committed, d.uncovered_weight, std::move(row)};
  }

 private:
  static constexpr std::size_t kShards = 64;
  static std::uint64_t key(std::uint32_t shape, const CollectionDistanceOptions& d) {
    return std::uint64_t{shape} * 4 + static_cast<std::uint64_t>(d.kind);
  }
  struct Entry {
    std::uint64_t committed = 0;
    double weight = 0.0;
    std::shared_ptr<const std::vector<double>> row;
  };
  struct Shard {
    mutable std::mutex mutex;
    std::unordered_map<std::uint64_t, Entry> rows;
  };
  std::array<Shard, kShards> shards_;
};

v1::DistanceKind distance_kind(CollectionDistance k) {
  switch (k) {
    case CollectionDistance::Energy:
      return v1::DISTANCE_KIND_ENERGY;
    case CollectionDistance::MeanEnergy:
      return v1::DISTANCE_KIND_MEAN_ENERGY;
    case CollectionDistance::Covered:
      return v1::DISTANCE_KIND_COVERED;
  }
  return v1::DISTANCE_KIND_UNSPECIFIED;
}

v1::MatchKind match_kind(std::uint8_t stored, bool swapped) {
  using storage::schema::MatchKind;
  switch (static_cast<MatchKind>(stored)) {
    case MatchKind::OneToOne:
      return v1::MATCH_KIND_ONE_TO_ONE;
    case MatchKind::Split:
      return swapped ? v1::MATCH_KIND_MERGE : v1::MATCH_KIND_SPLIT;
    case MatchKind::Merge:
      return swapped ? v1::MATCH_KIND_SPLIT : v1::MATCH_KIND_MERGE;
    case MatchKind::ManyToMany:
      return v1::MATCH_KIND_MANY_TO_MANY;
    case MatchKind::ToNothing:
      return v1::MATCH_KIND_TO_NOTHING;
  }
  return v1::MATCH_KIND_UNSPECIFIED;
}

v1::MatchOrigin match_origin(std::uint8_t stored) {
  switch (stored) {
    case 0:
      return v1::MATCH_ORIGIN_SEARCH;
    case 1:
      return v1::MATCH_ORIGIN_COVERAGE;
    case 2:
      return v1::MATCH_ORIGIN_EXPANSION;
    case 3:
      return v1::MATCH_ORIGIN_GIVEN;
    default:
      return v1::MATCH_ORIGIN_UNSPECIFIED;
  }
}

v1::SplitForm split_form(std::uint8_t stored) {
  switch (stored) {
    case 1:
      return v1::SPLIT_FORM_CLONE;
    case 2:
      return v1::SPLIT_FORM_CUT;
    default:
      return v1::SPLIT_FORM_NONE;
  }
}

void set_scores(const PlausibilityScores& scores, v1::InBetween* out) {
  out->set_plausible(scores.is_plausible());
  for (const auto& [filter, deviation] :
       {std::pair{"global_symmetry", scores.global_symmetry}, std::pair{"group_symmetry", scores.group_symmetry},
        std::pair{"contact", scores.contact}}) {
    v1::FilterDeviation* d = out->add_deviations();
    d->set_filter(filter);
    d->set_deviation(deviation);
  }
}

}  // namespace

struct QueryService::Impl {
  std::shared_ptr<const storage::StoreReader> reader;
  Options options;
  std::string bearer;  ///< "Bearer <token>"
  std::vector<ShapeInfo> shapes;
  std::unordered_map<std::string, std::uint32_t> by_name;
  mutable RecordCache cache;
  mutable std::mutex analysis_mutex;  ///< guards the two below: held to copy the pointer only
  std::shared_ptr<const storage::AnalysisReader> analysis;
  std::string analysis_problem = kAnalysisMissing;
  fs::path results;
  std::unique_ptr<BlendRuns> blends;
  mutable PreparedCache<LivePair> live_plans;
  mutable PreparedCache<MeshPair> mesh_plans;
  std::optional<StoreDistances> distances;  ///< inputs of the collection distances; empty when unreadable
  mutable RowCache rows;
  /// Admits LiveInBetween computations, oldest first; null = no limit (a gRPC thread per call).
  std::unique_ptr<FifoGate> live_gate;

  /// The analysis being served, holding `section`. \throw RpcError FAILED_PRECONDITION naming the command
  [[nodiscard]] std::shared_ptr<const storage::AnalysisReader> require_analysis(const char* section) const {
    std::shared_ptr<const storage::AnalysisReader> a;
    std::string problem;
    {
      std::lock_guard lock(analysis_mutex);
      a = analysis;
      problem = analysis_problem;
    }
    if (!a) fail(grpc::StatusCode::FAILED_PRECONDITION, problem);
    if (!a->manifest().has(section))
      fail(grpc::StatusCode::FAILED_PRECONDITION,
           fmt::format("{}: the store's analysis has none (run `topomorph analyze RESULTS` with it)", section));
    return a;
  }  ///< filled by const queries; its shards lock themselves

  Impl(std::shared_ptr<const storage::StoreReader> r, Options o)
      : reader(std::move(r)),
        options(std::move(o)),
        cache(options.correspondence_cache_bytes),
        results(options.results.empty() ? reader->dir() : options.results),
        blends(std::make_unique<BlendRuns>(results / kBlendRunsDir)),
        live_plans(options.live_plan_capacity),
        mesh_plans(options.mesh_plan_capacity),
        live_gate(options.live_slots > 0 ? std::make_unique<FifoGate>(options.live_slots) : nullptr) {
    if (!options.token.empty()) bearer = "Bearer " + options.token;
    const auto& list = reader->manifest().shapes;
    shapes.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      ShapeInfo info{list[i].name, list[i].part_count, {}, 0, 0, 0};
      try {
        const StructureGraph g = storage::parse_native_graph(list[i].graph_json, list[i].name);
        for (const Part& p : g.parts) {
          info.part_names.push_back(p.name);
          if (p.is_curve()) ++info.curves;
        }
        info.contacts = static_cast<std::uint32_t>(g.contacts.size());
        info.groups = static_cast<std::uint32_t>(g.groups.size());
      } catch (const Error& e) {
        spdlog::warn("shape {} ({}): graph text unreadable, served without part names: {}", i, list[i].name, e.what());
      }
      by_name.emplace(list[i].name, static_cast<std::uint32_t>(i));
      shapes.push_back(std::move(info));
    }
    try {
      distances.emplace(reader->manifest(), CoverageRule::Balanced);
    } catch (const Error& e) {
      spdlog::warn("collection distances unavailable (Nearest serves the stored distance only): {}", e.what());
    }
  }

  [[nodiscard]] bool authorized(const grpc::ServerContextBase& context) const {
    if (bearer.empty()) return true;
    const auto& md = context.client_metadata();
    const auto it = md.find("authorization");
    if (it == md.end()) return false;
    return equal_in_constant_time(std::string_view(it->second.data(), it->second.size()), bearer);
  }

  /// A callback RPC: answer() finished on the call's default reactor.
  template <class Body>
  grpc::ServerUnaryReactor* react(grpc::CallbackServerContext* context, const char* rpc, Body&& body) const {
    grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
    reactor->Finish(answer(context, rpc, std::forward<Body>(body)));
    return reactor;
  }

  /// Runs one RPC body: authentication, deadline, and the one mapping of errors to a status.
  template <class Body>
  grpc::Status answer(grpc::ServerContextBase* context, const char* rpc, Body&& body) const {
    if (!authorized(*context))
      return {grpc::StatusCode::UNAUTHENTICATED, "missing or wrong `authorization: Bearer <token>` metadata"};
    if (context->deadline() <= std::chrono::system_clock::now())
      return {grpc::StatusCode::DEADLINE_EXCEEDED, "deadline passed before the call started"};
    try {
      body();
      return grpc::Status::OK;
    } catch (const RpcError& e) {
      return {e.code, e.message};
    } catch (const NotFound& e) {
      return {grpc::StatusCode::NOT_FOUND, e.what()};
    } catch (const InvalidInput& e) {
      return {grpc::StatusCode::INVALID_ARGUMENT, e.what()};
    } catch (const StoreError& e) {
      // The detail names server files: it goes to the server's log, not to the client.
      spdlog::error("{}: store error: {}", rpc, e.what());
      return {grpc::StatusCode::DATA_LOSS, std::string(rpc) + ": the store is damaged here; run `topomorph store check`"};
    } catch (const std::exception& e) {
      spdlog::error("{}: {}", rpc, e.what());
      return {grpc::StatusCode::INTERNAL, std::string(rpc) + ": internal error (see the server log)"};
    }
  }

  /// The shape id a selector names. \throw RpcError INVALID_ARGUMENT naming `field`, NOT_FOUND
  [[nodiscard]] std::uint32_t resolve(const v1::ShapeSelector& s, bool present, const char* field) const {
    if (!present || s.selector_case() == v1::ShapeSelector::SELECTOR_NOT_SET)
      fail(grpc::StatusCode::INVALID_ARGUMENT, fmt::format("{}: required (a shape id or name)", field));
    if (s.selector_case() == v1::ShapeSelector::kId) {
      if (s.id() >= shapes.size())
        fail(grpc::StatusCode::NOT_FOUND,
             fmt::format("{}: no shape with id {} (the store has {} shapes)", field, s.id(), shapes.size()));
      return s.id();
    }
    const auto it = by_name.find(s.name());
    if (it == by_name.end()) fail(grpc::StatusCode::NOT_FOUND, fmt::format("{}: no shape named '{}'", field, s.name()));
    return it->second;
  }

  void summary(std::uint32_t id, v1::ShapeSummary* out) const {
    out->set_id(id);
    out->set_name(shapes[id].name);
    out->set_part_count(shapes[id].part_count);
  }

  void part(std::uint32_t shape, std::uint32_t part_id, v1::PartRef* out) const {
    out->set_id(part_id);
    const auto& names = shapes[shape].part_names;
    if (part_id < names.size()) out->set_name(names[part_id]);
  }

  /// The committed record of pair (i, j), i ≠ j, through the cache; nullptr while pending.
  [[nodiscard]] std::shared_ptr<const storage::PairRecord> record(std::uint32_t i, std::uint32_t j) const {
    const std::uint64_t key = pair_index(std::min(i, j), std::max(i, j), shapes.size());
    if (auto hit = cache.find(key)) return hit;
    auto fresh = reader->pair(i, j);
    if (!fresh) return nullptr;
    auto shared = std::make_shared<const storage::PairRecord>(std::move(*fresh));
    cache.insert(key, shared);
    return shared;
  }

  /// Shape `id`'s row of distance `d` (as `topomorph store nearest` computes it), cached per committed state.
  [[nodiscard]] std::shared_ptr<const std::vector<double>> distance_row(std::uint32_t id,
                                                                        const CollectionDistanceOptions& d) const {
    if (d.kind == CollectionDistance::Energy) return std::make_shared<const std::vector<double>>(reader->distance_row(id));
    if (!distances) throw StoreError("collection distances: a stored graph is unreadable");
    const std::uint64_t committed = reader->pairs_committed();
    if (auto hit = rows.find(id, d, committed)) return hit;
    const auto n = static_cast<std::uint32_t>(shapes.size());
    std::vector<double> row(n, std::numeric_limits<double>::quiet_NaN());
    row[id] = 0.0;
    for (std::uint32_t j = 0; j < n; ++j) {
      if (j == id) continue;
      const auto rec = record(id, j);
      if (rec && rec->ok) row[j] = collection_distance(distances->inputs(*rec), d);
    }
    auto shared = std::make_shared<const std::vector<double>>(std::move(row));
    rows.insert(id, d, committed, shared);
    return shared;
  }

  /// Key of the ordered pair a → b in the plan caches.
  [[nodiscard]] std::uint64_t ordered_key(std::uint32_t a, std::uint32_t b) const { return std::uint64_t{a} * shapes.size() + b; }

  /// Both shapes of a blend: resolved, and distinct. \throw RpcError INVALID_ARGUMENT / NOT_FOUND
  [[nodiscard]] std::pair<std::uint32_t, std::uint32_t> blend_shapes(const v1::ShapeSelector& sa, bool has_a,
                                                                     const v1::ShapeSelector& sb, bool has_b) const {
    const std::uint32_t a = resolve(sa, has_a, "a");
    const std::uint32_t b = resolve(sb, has_b, "b");
    if (a == b) fail(grpc::StatusCode::INVALID_ARGUMENT, fmt::format("b: the same shape as a ({})", shapes[a].name));
    return {a, b};
  }

  /// The committed, successful record of a ≠ b. \throw RpcError FAILED_PRECONDITION naming the pair
  [[nodiscard]] std::shared_ptr<const storage::PairRecord> blend_record(std::uint32_t a, std::uint32_t b) const {
    auto rec = record(a, b);
    if (!rec)
      fail(grpc::StatusCode::FAILED_PRECONDITION,
           fmt::format("{} -> {}: the pair's correspondence is not committed yet (`topomorph allpairs` is still writing or "
                       "stopped before it)",
                       shapes[a].name, shapes[b].name));
    if (!rec->ok)
      fail(grpc::StatusCode::FAILED_PRECONDITION,
           fmt::format("{} -> {}: the pair's correspondence failed ({}), so it cannot be blended", shapes[a].name, shapes[b].name,
                       rec->error));
    return rec;
  }

  /// Shape `id`'s structure graph as the store holds it. \throw StoreError when unreadable
  [[nodiscard]] StructureGraph stored_graph(std::uint32_t id) const {
    try {
      return storage::parse_native_graph(reader->manifest().shapes[id].graph_json, shapes[id].name);
    } catch (const Error& e) {
      throw StoreError(fmt::format("shape {}: stored graph unreadable: {}", shapes[id].name, e.what()));
    }
  }

  /// The pair a → b prepared for live in-betweens (cached).
  [[nodiscard]] std::shared_ptr<const LivePair> live_pair(std::uint32_t a, std::uint32_t b) const {
    const auto rec = blend_record(a, b);
    return live_plans.get(ordered_key(a, b),
                          [&] { return prepare_live_pair(stored_graph(a), stored_graph(b), record_correspondence(*rec, a)); });
  }

  /// Shape `id` read with its meshes from the file the store names (the store keeps graphs, not
  /// meshes). \throw RpcError FAILED_PRECONDITION when the file is unreadable or changed since
  [[nodiscard]] StructureGraph shape_with_meshes(std::uint32_t id) const {
    const fs::path named = reader->manifest().shapes[id].source_path;
    std::vector<fs::path> candidates{named};
    if (named.is_relative()) candidates.push_back(results.parent_path() / named);
    for (const fs::path& file : candidates) {
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) continue;
      StructureGraph g;
      try {
        g = storage::read_shape(file, {.load_meshes = true, .require_meshes = true});
      } catch (const Error& e) {
        spdlog::warn("GetMesh: shape {} ({}): {}", shapes[id].name, file.string(), e.what());
        fail(grpc::StatusCode::FAILED_PRECONDITION,
             fmt::format("shape {}: its shape file or part meshes are not readable on the server", shapes[id].name));
      }
      if (!same_skeletons(g, stored_graph(id), 1e-9))
        fail(grpc::StatusCode::FAILED_PRECONDITION,
             fmt::format("shape {}: its shape file changed since the store was made (rerun `topomorph allpairs`)",
                         shapes[id].name));
      return g;
    }
    spdlog::warn("GetMesh: shape {}: no file at {}", shapes[id].name, named.string());
    fail(grpc::StatusCode::FAILED_PRECONDITION,
         fmt::format("shape {}: the shape file the store was made from is not on the server, so it has no meshes",
                     shapes[id].name));
  }

  /// The pair a → b prepared for meshes (cached).
  [[nodiscard]] std::shared_ptr<const MeshPair> mesh_pair(std::uint32_t a, std::uint32_t b) const {
    const auto rec = blend_record(a, b);
    return mesh_plans.get(ordered_key(a, b), [&] {
      const StructureGraph source = shape_with_meshes(a);
      const StructureGraph target = shape_with_meshes(b);
      return prepare_mesh_pair(source, target, record_correspondence(*rec, a));
    });
  }

  /// A blend run as ListRuns and GetStoreStatus show it.
  static void blend_run_summary(const BlendRunSummary& b, v1::RunSummary* out) {
    out->set_kind("blends");
    out->set_name(b.run);
    out->set_tasks_committed(b.paths_committed);
    out->set_tasks_total(b.paths_total);
    out->set_still_writing(!b.complete);
    for (const char* rpc : {"ListBlendPaths", "GetInBetween", "GetMesh"}) out->add_served_by(rpc);
  }

  /// The blend run of a → b. \throw RpcError FAILED_PRECONDITION (no runs at all) / NOT_FOUND
  [[nodiscard]] std::shared_ptr<const BlendRunPair> blend_run(std::uint32_t a, std::uint32_t b) const {
    if (!blends->any()) fail(grpc::StatusCode::FAILED_PRECONDITION, kBlendMissing);
    auto run = blends->find(shapes[a].name, shapes[b].name);
    if (!run) {
      const bool reverse = blends->find(shapes[b].name, shapes[a].name) != nullptr;
      fail(grpc::StatusCode::NOT_FOUND,
           fmt::format("a, b: no blend run blends {} into {}{} (run `topomorph blends` for the pair)", shapes[a].name,
                       shapes[b].name, reverse ? "; one blends the reverse pair, ask with a and b swapped" : ""));
    }
    return run;
  }

  /// Streams `bytes` as MeshChunks. Stops early when the client has gone.
  void stream_mesh(const std::string& bytes, v1::MeshFormat format, grpc::ServerWriter<v1::MeshChunk>* writer) const {
    const std::size_t step = std::max<std::size_t>(options.mesh_chunk_bytes, 1024);
    for (std::size_t offset = 0; offset < bytes.size() || offset == 0; offset += step) {
      v1::MeshChunk chunk;
      chunk.set_data(bytes.substr(offset, step));
      chunk.set_offset(offset);
      chunk.set_total_bytes(bytes.size());
      chunk.set_format(format);
      if (!writer->Write(chunk)) return;
      if (bytes.empty()) return;
    }
  }

  void correspondence(std::uint32_t a, std::uint32_t b, v1::Correspondence* out) const {
    summary(a, out->mutable_source());
    summary(b, out->mutable_target());
    const auto rec = record(a, b);
    if (!rec) {
      out->set_state(v1::PAIR_STATE_PENDING);
      return;
    }
    if (!rec->ok) {
      out->set_state(v1::PAIR_STATE_FAILED);
      out->set_error(rec->error);
      return;
    }
    const bool swapped = a > b;  // the store keeps (min, max)
    out->set_state(v1::PAIR_STATE_COMPUTED);
    out->set_direction(rec->reversed == swapped ? v1::DIRECTION_SOURCE_TO_TARGET : v1::DIRECTION_TARGET_TO_SOURCE);
    out->set_turns(rec->target_turns);
    out->set_turned_shape(std::max(a, b));
    v1::Energies* e = out->mutable_energies();
    e->set_total(rec->energy);
    e->set_source_to_target(swapped ? rec->energy_backward : rec->energy_forward);
    e->set_target_to_source(swapped ? rec->energy_forward : rec->energy_backward);
    e->set_deformation(rec->deformation);
    e->set_connectivity(rec->connectivity);
    e->set_split(rec->split);

    // Rows come in match order; gather each match's parts in the asked orientation.
    struct Gathered {
      std::uint32_t index = 0;
      std::vector<std::uint32_t> source, target;
      std::uint8_t kind = 0, origin = 0, split = 0;
      std::vector<std::pair<std::uint32_t, std::uint32_t>> pieces;  ///< (piece, stored row index)
    };
    std::vector<Gathered> matches;
    for (std::size_t r = 0; r < rec->part_pairs.size(); ++r) {
      const auto& row = rec->part_pairs[r];
      if (matches.empty() || matches.back().index != row.match)
        matches.push_back({row.match, {}, {}, row.kind, row.origin, row.split, {}});
      Gathered& m = matches.back();
      const std::uint32_t s = swapped ? row.target_part : row.source_part;
      const std::uint32_t t = swapped ? row.source_part : row.target_part;
      if (s != storage::schema::kNoPart) m.source.push_back(s);
      if (t != storage::schema::kNoPart) m.target.push_back(t);
      if (row.piece != storage::schema::kNoPiece) m.pieces.emplace_back(row.piece, static_cast<std::uint32_t>(r));
    }
    for (Gathered& m : matches) {
      for (auto* side : {&m.source, &m.target}) {
        std::sort(side->begin(), side->end());
        side->erase(std::unique(side->begin(), side->end()), side->end());
      }
      v1::PartMatch* pm = out->add_matches();
      pm->set_index(m.index);
      for (std::uint32_t p : m.source) part(a, p, pm->add_source_parts());
      for (std::uint32_t p : m.target) part(b, p, pm->add_target_parts());
      pm->set_kind(match_kind(m.kind, swapped));
      pm->set_origin(match_origin(m.origin));
      pm->set_split(split_form(m.split));
      // The many side's part of each cut row received the piece.
      const bool many_on_source = m.source.size() > 1 && m.target.size() <= 1;
      std::sort(m.pieces.begin(), m.pieces.end());
      for (const auto& [piece, r] : m.pieces) {
        const auto& row = rec->part_pairs[r];
        v1::CutPiece* cp = pm->add_pieces();
        cp->set_on_source(many_on_source);
        cp->set_part(many_on_source != swapped ? row.source_part : row.target_part);
        cp->set_piece(piece);
      }
    }
    std::vector<std::uint32_t> unmatched_source, unmatched_target;
    for (const auto& u : rec->unmatched) ((u.side == 0) != swapped ? unmatched_source : unmatched_target).push_back(u.part);
    std::sort(unmatched_source.begin(), unmatched_source.end());
    std::sort(unmatched_target.begin(), unmatched_target.end());
    for (std::uint32_t p : unmatched_source) part(a, p, out->add_unmatched_source());
    for (std::uint32_t p : unmatched_target) part(b, p, out->add_unmatched_target());
  }
};

QueryService::QueryService(std::shared_ptr<const storage::StoreReader> reader, Options options)
    : impl_(std::make_unique<Impl>(std::move(reader), std::move(options))) {}
QueryService::~QueryService() = default;

void QueryService::set_analysis(std::shared_ptr<const storage::AnalysisReader> analysis, std::string problem) {
  std::lock_guard lock(impl_->analysis_mutex);
  impl_->analysis = std::move(analysis);
  impl_->analysis_problem = impl_->analysis ? std::string() : std::move(problem);
}

grpc::ServerUnaryReactor* QueryService::GetStoreStatus(grpc::CallbackServerContext* context, const v1::GetStoreStatusRequest*,
                                                       v1::StoreStatus* response) {
  return impl_->react(context, "GetStoreStatus", [&] {
    const storage::StoreReader& r = *impl_->reader;
    const auto& m = r.manifest();
    response->set_run_kind(storage::schema::kRunAllPairs);
    response->set_method(m.method);
    response->set_seed(m.seed);
    response->set_collection_fingerprint(m.fingerprint());
    response->set_shape_count(r.shape_count());
    const std::uint64_t committed = r.pairs_committed();
    response->set_pairs_total(r.pair_total());
    response->set_pairs_committed(committed);
    response->set_pairs_failed(r.pairs_failed());
    response->set_complete(committed == r.pair_total());
    response->set_still_writing(committed < r.pair_total());
    response->set_consolidated(r.has_results());
    response->set_consolidated_pairs(r.results_pairs());
    response->set_schema_version(static_cast<std::uint32_t>(storage::schema::kVersion));
    response->set_store_tool_version(m.tool_version);
    response->set_server_version(impl_->options.server_version);
    for (const std::string& line : storage::parameter_lines(m.parameters)) response->add_parameters(line);
    for (const std::string& lost : r.lost_batches())
      response->add_lost_batches(fs::path(lost.substr(0, lost.find(':'))).filename().string() + " (missing or damaged)");
    for (const BlendRunSummary& b : impl_->blends->summaries()) impl_->blend_run_summary(b, response->add_blend_runs());
  });
}

grpc::Status QueryService::ListRuns(grpc::ServerContext* context, const v1::ListRunsRequest*, v1::RunList* response) {
  return impl_->answer(context, "ListRuns", [&] {
    const storage::StoreReader& r = *impl_->reader;
    v1::RunSummary* run = response->add_runs();
    run->set_kind(storage::schema::kRunAllPairs);
    run->set_tasks_committed(r.pairs_committed());
    run->set_tasks_total(r.pair_total());
    run->set_still_writing(run->tasks_committed() < run->tasks_total());
    run->set_tool_version(r.manifest().tool_version);
    for (const char* rpc : {"GetStoreStatus", "ListShapes", "GetShape", "GetDistance", "GetDistanceRow", "Nearest",
                            "GetCorrespondence", "LiveInBetween", "GetMesh"})
      run->add_served_by(rpc);
    for (const BlendRunSummary& b : impl_->blends->summaries()) impl_->blend_run_summary(b, response->add_runs());
    std::shared_ptr<const storage::AnalysisReader> a;
    {
      std::lock_guard lock(impl_->analysis_mutex);
      a = impl_->analysis;
    }
    if (!a) return;
    v1::RunSummary* an = response->add_runs();
    an->set_kind("analysis");
    const auto& done = a->manifest().analyses;
    an->set_tasks_committed(done.size());
    an->set_tasks_total(done.size());
    an->set_tool_version(a->manifest().tool_version);
    const std::pair<const char*, const char*> served[] = {{storage::schema::kAnalysisMedoids, "GetMedoids"},
                                                          {storage::schema::kAnalysisClusters, "GetClusters"},
                                                          {storage::schema::kAnalysisParts, "GetPartClasses"},
                                                          {storage::schema::kAnalysisEmbedding, "GetEmbedding"},
                                                          {storage::schema::kAnalysisTransitive, "GetTransitiveCorrespondence"}};
    for (const auto& [section, rpc] : served)
      if (a->manifest().has(section)) an->add_served_by(rpc);
  });
}

grpc::Status QueryService::ListShapes(grpc::ServerContext* context, const v1::ListShapesRequest* request,
                                      v1::ShapeList* response) {
  return impl_->answer(context, "ListShapes", [&] {
    const auto n = static_cast<std::uint32_t>(impl_->shapes.size());
    response->set_shape_count(n);
    const std::uint32_t begin = std::min(request->offset(), n);
    const std::uint32_t end = request->limit() == 0 ? n : begin + std::min(request->limit(), n - begin);
    for (std::uint32_t i = begin; i < end; ++i) impl_->summary(i, response->add_shapes());
  });
}

grpc::Status QueryService::GetShape(grpc::ServerContext* context, const v1::GetShapeRequest* request, v1::Shape* response) {
  return impl_->answer(context, "GetShape", [&] {
    const std::uint32_t id = impl_->resolve(request->shape(), request->has_shape(), "shape");
    const ShapeInfo& info = impl_->shapes[id];
    impl_->summary(id, response->mutable_summary());
    response->set_graph_json(impl_->reader->manifest().shapes[id].graph_json);
    for (std::uint32_t p = 0; p < info.part_names.size(); ++p) impl_->part(id, p, response->add_parts());
    response->set_curve_count(info.curves);
    response->set_contact_count(info.contacts);
    response->set_group_count(info.groups);
  });
}

grpc::ServerUnaryReactor* QueryService::GetDistance(grpc::CallbackServerContext* context, const v1::GetDistanceRequest* request,
                                                    v1::Distance* response) {
  return impl_->react(context, "GetDistance", [&] {
    const std::uint32_t a = impl_->resolve(request->a(), request->has_a(), "a");
    const std::uint32_t b = impl_->resolve(request->b(), request->has_b(), "b");
    response->set_a(a);
    response->set_b(b);
    const double d = impl_->reader->distance(a, b);
    response->set_distance(d);
    if (!std::isnan(d)) {
      response->set_state(v1::PAIR_STATE_COMPUTED);
      return;
    }
    // NaN: failed or not yet committed; only the record tells which.
    const auto rec = impl_->record(a, b);
    response->set_state(rec ? v1::PAIR_STATE_FAILED : v1::PAIR_STATE_PENDING);
  });
}

grpc::ServerUnaryReactor* QueryService::GetDistanceRow(grpc::CallbackServerContext* context,
                                                       const v1::GetDistanceRowRequest* request, v1::DistanceRow* response) {
  return impl_->react(context, "GetDistanceRow", [&] {
    const std::uint32_t id = impl_->resolve(request->shape(), request->has_shape(), "shape");
    const std::vector<double> row = impl_->reader->distance_row(id);
    response->set_shape(id);
    response->mutable_distances()->Add(row.begin(), row.end());
    const auto computed = std::count_if(row.begin(), row.end(), [](double d) { return !std::isnan(d); });
    response->set_computed(static_cast<std::uint32_t>(computed - 1));
  });
}

grpc::ServerUnaryReactor* QueryService::Nearest(grpc::CallbackServerContext* context, const v1::NearestRequest* request,
                                                v1::NearestShapes* response) {
  return impl_->react(context, "Nearest", [&] {
    const std::uint32_t id = impl_->resolve(request->shape(), request->has_shape(), "shape");
    if (request->k() == 0) fail(grpc::StatusCode::INVALID_ARGUMENT, "k: must be at least 1");
    CollectionDistanceOptions d;
    switch (request->distance()) {
      case v1::DISTANCE_KIND_UNSPECIFIED:
      case v1::DISTANCE_KIND_COVERED:
        d.kind = CollectionDistance::Covered;
        break;
      case v1::DISTANCE_KIND_MEAN_ENERGY:
        d.kind = CollectionDistance::MeanEnergy;
        break;
      case v1::DISTANCE_KIND_ENERGY:
        d.kind = CollectionDistance::Energy;
        break;
      default:
        fail(grpc::StatusCode::INVALID_ARGUMENT, fmt::format("distance: unknown kind {}", static_cast<int>(request->distance())));
    }
    if (request->has_uncovered_weight()) {
      if (!(std::isfinite(request->uncovered_weight()) && request->uncovered_weight() >= 0.0))
        fail(grpc::StatusCode::INVALID_ARGUMENT,
             fmt::format("uncovered_weight: {} is not a finite value >= 0", request->uncovered_weight()));
      d.uncovered_weight = request->uncovered_weight();
    }
    response->set_distance(distance_kind(d.kind));
    if (d.kind == CollectionDistance::Covered) response->set_uncovered_weight(d.uncovered_weight);
    impl_->summary(id, response->mutable_shape());
    for (const Neighbour& nb : nearest_shapes(*impl_->distance_row(id, d), id, request->k())) {
      v1::Neighbour* out = response->add_neighbours();
      impl_->summary(nb.shape, out->mutable_shape());
      out->set_distance(nb.distance);
    }
  });
}

grpc::ServerUnaryReactor* QueryService::GetCorrespondence(grpc::CallbackServerContext* context,
                                                          const v1::GetCorrespondenceRequest* request,
                                                          v1::Correspondence* response) {
  return impl_->react(context, "GetCorrespondence", [&] {
    const std::uint32_t a = impl_->resolve(request->a(), request->has_a(), "a");
    const std::uint32_t b = impl_->resolve(request->b(), request->has_b(), "b");
    if (a == b) fail(grpc::StatusCode::INVALID_ARGUMENT, fmt::format("b: the same shape as a ({})", impl_->shapes[a].name));
    impl_->correspondence(a, b, response);
  });
}

grpc::Status QueryService::GetMedoids(grpc::ServerContext* context, const v1::GetMedoidsRequest*, v1::Medoids* response) {
  return impl_->answer(context, "GetMedoids", [&] {
    const auto a = impl_->require_analysis(storage::schema::kAnalysisMedoids);
    const auto n = static_cast<std::uint32_t>(impl_->shapes.size());
    const auto& categories = a->shapes().category_names;
    for (const storage::schema::MedoidRow& row : a->medoids()) {
      if (row.shape >= n) throw StoreError(fmt::format("analysis medoid row names shape {} of {}", row.shape, n));
      v1::Medoid* m = response->add_medoids();
      using storage::schema::MedoidSet;
      switch (static_cast<MedoidSet>(row.set)) {
        case MedoidSet::All:
          m->set_set("collection");
          break;
        case MedoidSet::Category:
          m->set_set("category");
          if (row.group < categories.size()) m->set_group(categories[row.group]);
          break;
        case MedoidSet::Cluster:
          m->set_set("cluster");
          m->set_group(std::to_string(row.group));
          break;
      }
      impl_->summary(row.shape, m->mutable_shape());
      m->set_members(row.members);
      m->set_distance_sum(row.distance_sum);
      m->set_missing(row.missing);
    }
    const storage::KMedoidsRecord& km = a->k_medoids();
    for (std::uint32_t id : km.medoids) {
      if (id >= n) throw StoreError(fmt::format("analysis k-medoid names shape {} of {}", id, n));
      impl_->summary(id, response->add_k_medoids());
    }
    response->mutable_assignment()->Add(km.assignment.begin(), km.assignment.end());
    response->set_cost(km.cost);
  });
}

grpc::Status QueryService::GetClusters(grpc::ServerContext* context, const v1::GetClustersRequest*, v1::Clusters* response) {
  return impl_->answer(context, "GetClusters", [&] {
    const auto a = impl_->require_analysis(storage::schema::kAnalysisClusters);
    const storage::ShapeClusterRecord& c = a->clusters();
    response->mutable_cluster()->Add(c.cluster.begin(), c.cluster.end());
    response->set_count(c.count);
    response->set_silhouette(c.silhouette);
    response->set_cut(c.cut);
    for (const auto& row : c.dendrogram) {
      v1::Merge* m = response->add_dendrogram();
      m->set_a(row.a);
      m->set_b(row.b);
      m->set_height(row.height);
      m->set_size(row.size);
    }
  });
}

grpc::Status QueryService::GetPartClasses(grpc::ServerContext* context, const v1::GetPartClassesRequest* request,
                                          v1::PartClasses* response) {
  return impl_->answer(context, "GetPartClasses", [&] {
    std::vector<std::uint32_t> which;
    for (int k = 0; k < request->shapes_size(); ++k)
      which.push_back(impl_->resolve(request->shapes(k), true, fmt::format("shapes[{}]", k).c_str()));
    const auto a = impl_->require_analysis(storage::schema::kAnalysisParts);
    const storage::PartClassRecord& p = a->parts();
    const auto n = static_cast<std::uint32_t>(impl_->shapes.size());
    if (p.shape_offsets.size() != std::size_t{n} + 1 || p.shape_offsets.back() != p.part_class.size())
      throw StoreError("analysis part classes do not cover the store's shapes");
    if (which.empty())
      for (std::uint32_t i = 0; i < n; ++i) which.push_back(i);
    for (std::uint32_t i : which) {
      v1::ShapePartClasses* out = response->add_shapes();
      impl_->summary(i, out->mutable_shape());
      out->mutable_part_class()->Add(p.part_class.begin() + static_cast<std::ptrdiff_t>(p.shape_offsets[i]),
                                     p.part_class.begin() + static_cast<std::ptrdiff_t>(p.shape_offsets[i + 1]));
    }
    std::uint32_t classes = 0;
    for (const auto& set : p.sets) classes = std::max(classes, set.class_begin + set.classes);
    response->set_class_count(classes);
  });
}

grpc::Status QueryService::GetEmbedding(grpc::ServerContext* context, const v1::GetEmbeddingRequest*, v1::Embedding* response) {
  return impl_->answer(context, "GetEmbedding", [&] {
    const auto a = impl_->require_analysis(storage::schema::kAnalysisEmbedding);
    const storage::EmbeddingRecord& e = a->embedding();
    const auto n = static_cast<std::uint32_t>(impl_->shapes.size());
    if (e.points.size() != 2 * std::size_t{n}) throw StoreError("analysis embedding does not have one point per shape");
    for (std::uint32_t i = 0; i < n; ++i) {
      v1::MapPoint* pt = response->add_points();
      impl_->summary(i, pt->mutable_shape());
      pt->set_x(e.points[2 * i]);
      pt->set_y(e.points[2 * i + 1]);
    }
    for (const auto& edge : e.edges) {
      v1::MapEdge* out = response->add_edges();
      out->set_a(edge.a);
      out->set_b(edge.b);
      out->set_distance(edge.distance);
    }
    response->set_stress(e.stress);
  });
}

grpc::Status QueryService::GetTransitiveCorrespondence(grpc::ServerContext* context,
                                                       const v1::GetTransitiveCorrespondenceRequest* request,
                                                       v1::TransitiveCorrespondence* response) {
  return impl_->answer(context, "GetTransitiveCorrespondence", [&] {
    const std::uint32_t a = impl_->resolve(request->a(), request->has_a(), "a");
    const std::uint32_t b = impl_->resolve(request->b(), request->has_b(), "b");
    if (a == b) fail(grpc::StatusCode::INVALID_ARGUMENT, fmt::format("b: the same shape as a ({})", impl_->shapes[a].name));
    const auto an = impl_->require_analysis(storage::schema::kAnalysisTransitive);
    impl_->summary(a, response->mutable_source());
    impl_->summary(b, response->mutable_target());
    const auto record = an->transitive(a, b);
    if (!record) return;
    response->set_has_bridge(true);
    for (std::uint32_t id : record->path) {
      if (id >= impl_->shapes.size()) throw StoreError(fmt::format("analysis bridge path names shape {}", id));
      impl_->summary(id, response->add_path());
    }
    response->set_direct_distance(record->row.direct_distance);
    response->set_cost(record->row.cost);
    for (const auto& [source, target] : record->part_pairs) {
      v1::PartPairRef* pp = response->add_part_pairs();
      impl_->part(a, static_cast<std::uint32_t>(source.index()), pp->mutable_source());
      impl_->part(b, static_cast<std::uint32_t>(target.index()), pp->mutable_target());
    }
  });
}

grpc::Status QueryService::ListBlendPaths(grpc::ServerContext* context, const v1::ListBlendPathsRequest* request,
                                          v1::BlendPaths* response) {
  return impl_->answer(context, "ListBlendPaths", [&] {
    const auto [a, b] = impl_->blend_shapes(request->a(), request->has_a(), request->b(), request->has_b());
    const auto run = impl_->blend_run(a, b);
    impl_->summary(a, response->mutable_source());
    impl_->summary(b, response->mutable_target());
    const BlendRunPair& r = *run;
    for (std::uint32_t p : r.ranking()) {
      if (p >= r.paths().size()) throw StoreError(fmt::format("blend run {}: ranking names path {}", run->run, p));
      const storage::BlendPathInfo& info = r.paths()[p];
      v1::BlendPath* out = response->add_paths();
      out->set_index(p);
      out->set_score(info.score);
      const storage::BlendPathKept kept = info.ok ? r.kept(p) : storage::BlendPathKept{};
      out->set_inbetween_count(kept.count);
      for (const auto& [filter, deviation] :
           {std::pair{"global_symmetry", kept.global_symmetry}, std::pair{"group_symmetry", kept.group_symmetry},
            std::pair{"contact", kept.contact}}) {
        v1::FilterDeviation* d = out->add_deviations();
        d->set_filter(filter);
        d->set_deviation(deviation);
      }
    }
  });
}

grpc::Status QueryService::GetInBetween(grpc::ServerContext* context, const v1::GetInBetweenRequest* request,
                                        v1::InBetween* response) {
  return impl_->answer(context, "GetInBetween", [&] {
    const auto [a, b] = impl_->blend_shapes(request->a(), request->has_a(), request->b(), request->has_b());
    const auto run = impl_->blend_run(a, b);
    StructureGraph graph;
    {
      const BlendRunPair& r = *run;
      if (request->path() >= r.paths().size())
        fail(grpc::StatusCode::NOT_FOUND,
             fmt::format("path: no path {} (the blend run has paths 0 .. {})", request->path(), r.paths().size() - 1));
      const storage::BlendInBetweenInfo info = r.inbetween_info(request->path(), request->index());
      graph = r.read_inbetween(request->path(), request->index());
      response->set_t(info.t);
      set_scores(info.scores, response);
    }
    impl_->summary(a, response->mutable_source());
    impl_->summary(b, response->mutable_target());
    response->set_part_count(static_cast<std::uint32_t>(graph.part_count()));
    response->set_graph_json(storage::format_native_graph(graph));
  });
}

namespace {
/// t of a live request. \throw RpcError INVALID_ARGUMENT naming t
double live_t(double t) {
  if (!(t >= 0.0 && t <= 1.0)) fail(grpc::StatusCode::INVALID_ARGUMENT, fmt::format("t: {} is outside [0, 1]", t));
  return t;
}
}  // namespace

grpc::Status QueryService::LiveInBetween(grpc::ServerContext* context, const v1::LiveInBetweenRequest* request,
                                         v1::InBetween* response) {
  return impl_->answer(context, "LiveInBetween", [&] {
    const auto [a, b] = impl_->blend_shapes(request->a(), request->has_a(), request->b(), request->has_b());
    const double t = live_t(request->t());
    std::optional<FifoGate::Pass> pass;
    if (impl_->live_gate) pass.emplace(*impl_->live_gate, context->deadline());
    if (pass && !pass->admitted())
      fail(grpc::StatusCode::DEADLINE_EXCEEDED, "LiveInBetween: the deadline passed while waiting for a free core (server busy)");
    const auto live = impl_->live_pair(a, b);
    InBetween ib = evaluate_inbetween(*live->plan, live->order, t);
    ib.graph.name = fmt::format("{}-{}-t{}", impl_->shapes[a].name, impl_->shapes[b].name, t);
    impl_->summary(a, response->mutable_source());
    impl_->summary(b, response->mutable_target());
    response->set_t(t);
    response->set_part_count(static_cast<std::uint32_t>(ib.graph.part_count()));
    response->set_graph_json(storage::format_native_graph(ib.graph));
    set_scores(ib.scores, response);
  });
}

grpc::Status QueryService::GetMesh(grpc::ServerContext* context, const v1::GetMeshRequest* request,
                                   grpc::ServerWriter<v1::MeshChunk>* writer) {
  return impl_->answer(context, "GetMesh", [&] {
    if (request->source_case() == v1::GetMeshRequest::SOURCE_NOT_SET)
      fail(grpc::StatusCode::INVALID_ARGUMENT, "source: required (stored or live)");
    if (request->format() != v1::MESH_FORMAT_OBJ && request->format() != v1::MESH_FORMAT_PLY)
      fail(grpc::StatusCode::INVALID_ARGUMENT, "format: required (MESH_FORMAT_OBJ or MESH_FORMAT_PLY)");
    std::shared_ptr<const MeshPair> pair;
    InBetween ib;
    if (request->has_live()) {
      const v1::LiveInBetweenRequest& live = request->live();
      const auto [a, b] = impl_->blend_shapes(live.a(), live.has_a(), live.b(), live.has_b());
      const double t = live_t(live.t());
      pair = impl_->mesh_pair(a, b);
      ib = evaluate_inbetween(*pair->plan, pair->order, t);
    } else {
      const v1::GetInBetweenRequest& stored = request->stored();
      const auto [a, b] = impl_->blend_shapes(stored.a(), stored.has_a(), stored.b(), stored.has_b());
      const auto run = impl_->blend_run(a, b);
      StructureGraph graph;
      BlendOrder order;
      double t = 0.0;
      std::vector<std::string> nodes;
      {
        const BlendRunPair& r = *run;
        if (stored.path() >= r.paths().size())
          fail(grpc::StatusCode::NOT_FOUND,
               fmt::format("stored.path: no path {} (the blend run has paths 0 .. {})", stored.path(), r.paths().size() - 1));
        t = r.inbetween_info(stored.path(), stored.index()).t;
        graph = r.read_inbetween(stored.path(), stored.index());
        order = r.paths()[stored.path()].order;
        nodes = r.node_names();
      }
      pair = impl_->mesh_pair(a, b);
      std::vector<std::string> planned;
      for (const AugmentedNode& n : pair->plan->graph().nodes) planned.push_back(n.name);
      if (planned != nodes)
        fail(grpc::StatusCode::FAILED_PRECONDITION,
             fmt::format("blend run {}: blended with another correspondence than the store's, so its in-betweens cannot "
                         "be meshed here (mesh them with `topomorph mesh`)",
                         run->run));
      ib = evaluate_inbetween(*pair->plan, order, t);
      if (!same_skeletons(ib.graph, graph, 1e-6 * pair->plan->scale()))
        fail(grpc::StatusCode::FAILED_PRECONDITION,
             fmt::format("blend run {}: path {} in-between {} is not reproduced from the store's shapes (mesh it with "
                         "`topomorph mesh`)",
                         run->run, stored.path(), stored.index()));
    }
    if (context->IsCancelled()) fail(grpc::StatusCode::CANCELLED, "cancelled by the client");
    const TriangleMesh mesh = mesh_of_inbetween(*pair, ib);
    if (context->IsCancelled()) fail(grpc::StatusCode::CANCELLED, "cancelled by the client");
    const std::string bytes = request->format() == v1::MESH_FORMAT_OBJ ? storage::format_obj(mesh) : storage::format_ply(mesh);
    impl_->stream_mesh(bytes, request->format(), writer);
  });
}

void QueryService::rescan_blends() { impl_->blends->rescan(); }

}  // namespace topomorph::engine
