// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph blends RESULTS --pairs nearest:K|all|FILE --paths N --inbetweens B` (issue 11):
// blends at scale over an all-pairs store. The pairs and their stored correspondences come from
// RESULTS (storage::StoreReader); every (pair, path) is one task through the same dispatcher, MPI
// session, progress and crash-safe blend run store as `topomorph blend`, in RESULTS/blends/<RUN>/.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "core/collection/collection_distance.h"
#include "core/collection/nearest_shapes.h"
#include "core/common/errors.h"
#include "engine/cli/blend_run.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "engine/cli/store_distances.h"
#include "scheduler/interrupt.h"
#include "scheduler/local_executor.h"
#include "scheduler/mpi_session.h"
#include "scheduler/progress.h"
#include "scheduler/task_dispatcher.h"
#include "storage/blend_store.h"
#include "storage/native_graph.h"
#include "storage/result_schema.h"
#include "storage/store_reader.h"
#include "workers/blend_task.h"

namespace topomorph::engine {
namespace fs = std::filesystem;

namespace {

/// Exit code of a run in which some paths failed (as `blend`).
constexpr int kExitSomePathsFailed = 2;

struct BlendsOptions {
  fs::path results;
  std::string pairs = "nearest:1";
  std::string run = storage::schema::kDefaultBlendRun;
  std::size_t paths = 20, inbetweens = 20, distinct = 4;
  std::uint64_t seed = kDefaultSeed;
  std::size_t threads = 0;
  bool resume = false;
  std::size_t batch_paths = 64;
  double batch_seconds = 10.0;
};

/// A selected pair by shape ids of the store: source → target.
using ShapePair = std::pair<std::uint32_t, std::uint32_t>;

/// nearest:K — each shape with its K nearest by the default distance of `store nearest` (covered,
/// its default λ), as unordered pairs (lower shape id as the source), deduplicated, ascending.
std::vector<ShapePair> nearest_pairs(const storage::StoreReader& reader, std::size_t k) {
  const CollectionDistanceOptions distance{.kind = CollectionDistance::Covered,
                                           .uncovered_weight = CollectionDistanceOptions{}.uncovered_weight};
  const StoreDistances inputs(reader.manifest(), CoverageRule::Balanced);
  std::set<ShapePair> pairs;
  for (std::uint32_t i = 0; i < reader.shape_count(); ++i)
    for (const Neighbour& nb : nearest_shapes(inputs.row(reader, i, distance), i, k))
      pairs.insert({std::min(i, nb.shape), std::max(i, nb.shape)});
  return {pairs.begin(), pairs.end()};
}

std::vector<ShapePair> all_pairs(const storage::StoreReader& reader) {
  std::vector<ShapePair> pairs;
  for (std::uint32_t i = 0; i < reader.shape_count(); ++i)
    for (std::uint32_t j = i + 1; j < reader.shape_count(); ++j) pairs.emplace_back(i, j);
  return pairs;
}

/// FILE — one pair per line, `SOURCE TARGET` (shape names of the store); blank lines and lines
/// starting with '#' are skipped. Errors name the file and line: InvalidInput for a malformed line,
/// a shape paired with itself or a repeated pair; NotFound for an unknown name.
std::vector<ShapePair> parse_blend_pairs_file(const std::string& text, const std::string& file,
                                              const std::function<std::optional<std::uint32_t>(const std::string&)>& shape_id) {
  std::vector<ShapePair> pairs;
  std::map<ShapePair, std::size_t> seen;
  std::istringstream in(text);
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.empty() || w[0].starts_with('#')) continue;
    const std::string where = fmt::format("{}:{}", file, number);
    if (w.size() != 2)
      throw InvalidInput(
          fmt::format("{}: expected `SOURCE TARGET` (two shape names), got {} word(s): '{}'", where, w.size(), line));
    ShapePair p;
    for (std::size_t side = 0; side < 2; ++side) {
      const auto id = shape_id(w[side]);
      if (!id) throw NotFound(fmt::format("{}: the store has no shape '{}'", where, w[side]));
      (side == 0 ? p.first : p.second) = *id;
    }
    if (p.first == p.second) throw InvalidInput(fmt::format("{}: shape '{}' paired with itself", where, w[0]));
    if (const auto [it, fresh] = seen.emplace(p, number); !fresh)
      throw InvalidInput(fmt::format("{}: pair {} {} repeats line {}", where, w[0], w[1], it->second));
    pairs.push_back(p);
  }
  if (pairs.empty()) throw InvalidInput(file + ": names no pair (expected lines `SOURCE TARGET`)");
  return pairs;
}

std::vector<ShapePair> select_pairs(const storage::StoreReader& reader, const std::string& spec) {
  if (spec == "all") return all_pairs(reader);
  if (spec.starts_with("nearest:")) {
    const std::string k = spec.substr(8);
    std::size_t value = 0;
    try {
      std::size_t used = 0;
      value = std::stoul(k, &used);
      if (used != k.size()) value = 0;
    } catch (const std::exception&) {
      value = 0;
    }
    if (value == 0) throw InvalidInput("--pairs " + spec + ": K of nearest:K must be a whole number ≥ 1");
    return nearest_pairs(reader, value);
  }
  std::error_code ec;
  if (!fs::is_regular_file(spec, ec))
    throw MissingInput("--pairs " + spec + ": neither nearest:K, all, nor a readable pairs file");
  std::ifstream in(spec, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const auto& shapes = reader.manifest().shapes;
  return parse_blend_pairs_file(ss.str(), spec, [&](const std::string& name) -> std::optional<std::uint32_t> {
    for (std::size_t i = 0; i < shapes.size(); ++i)
      if (shapes[i].name == name) return static_cast<std::uint32_t>(i);
    return std::nullopt;
  });
}

/// The stored correspondence of pair (a, b) oriented a → b: the matches of the record's part pair
/// rows (parts in first-seen order, split form and Cut pieces kept; matches with an empty side
/// leave their parts unmatched).
Correspondence stored_correspondence(const storage::PairRecord& record, std::uint32_t a) {
  const bool flipped = record.source != a;
  std::map<std::uint32_t, std::size_t> by_match;
  std::vector<PartMatch> matches;
  std::vector<std::map<std::uint32_t, std::uint16_t>> pieces;  // per match: part of the many side → piece
  for (const storage::schema::PartPairRow& row : record.part_pairs) {
    auto [it, fresh] = by_match.emplace(row.match, matches.size());
    if (fresh) {
      PartMatch m;
      m.origin = static_cast<MatchOrigin>(row.origin);
      m.split = static_cast<SplitForm>(row.split);
      matches.push_back(std::move(m));
      pieces.emplace_back();
    }
    PartMatch& m = matches[it->second];
    const std::uint32_t s = flipped ? row.target_part : row.source_part;
    const std::uint32_t t = flipped ? row.source_part : row.target_part;
    const auto add = [](std::vector<PartId>& side, std::uint32_t part) {
      if (part != storage::schema::kNoPart && std::find(side.begin(), side.end(), PartId(part)) == side.end())
        side.emplace_back(part);
    };
    add(m.source, s);
    add(m.target, t);
    if (row.piece != storage::schema::kNoPiece) {
      // The piece belongs to the part of the many side: the targets of a split, the sources of a merge.
      const bool merge = row.kind == static_cast<std::uint8_t>(storage::schema::MatchKind::Merge);
      const std::uint32_t many = merge != flipped ? s : t;
      pieces[it->second][many] = row.piece;
    }
  }
  Correspondence c;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    PartMatch& m = matches[k];
    if (m.source.empty() || m.target.empty()) continue;
    if (!pieces[k].empty()) {
      const std::vector<PartId>& many = m.target.size() > 1 ? m.target : m.source;
      for (PartId p : many) m.pieces.push_back(pieces[k].count(p.value) ? pieces[k].at(p.value) : std::uint16_t{0});
    }
    c.matches.push_back(std::move(m));
  }
  return c;
}

/// One selected pair, ready for its tasks.
struct BlendsPair {
  std::uint32_t source = 0, target = 0;  ///< shape ids of the store
  StructureGraph source_graph, target_graph;
  Correspondence correspondence;
  workers::PreparedBlendPair prepared;
  std::string error;  ///< the pair's error as the manifest records it
};

/// CPU seconds (user + system) of this process so far.
double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

int blends_action(const BlendsOptions& o, const GlobalOptions& global) {
  const auto process_start = std::chrono::steady_clock::now();
  const scheduler::MpiSession session;
  scheduler::install_interrupt_handlers();
  if (!session.is_master()) spdlog::set_level(spdlog::level::warn);
  if (o.run.empty() || o.run.find('/') != std::string::npos || o.run == "." || o.run == "..")
    throw InvalidInput("--run " + o.run + ": a run name is one folder name (no '/')");
  // Every rank reads the store and prepares the pairs (deterministic, so all ranks agree).
  const auto reader = storage::StoreReader::open(o.results);
  const storage::AllPairsManifest& store = reader->manifest();
  const std::vector<ShapePair> selected = select_pairs(*reader, o.pairs);
  workers::BlendParameters parameters;
  parameters.seed = o.seed;
  parameters.options.paths = o.paths;
  parameters.options.inbetweens = o.inbetweens;
  parameters.options.distinct = o.distinct;
  std::vector<BlendsPair> pairs;
  pairs.reserve(selected.size());
  std::size_t unusable = 0;
  for (const auto& [a, b] : selected) {
    BlendsPair p;
    p.source = a;
    p.target = b;
    p.source_graph =
        storage::parse_native_graph(store.shapes[a].graph_json, store.shapes[a].name + " (graph stored in the manifest)");
    p.target_graph =
        storage::parse_native_graph(store.shapes[b].graph_json, store.shapes[b].name + " (graph stored in the manifest)");
    const auto record = reader->pair(a, b);
    if (!record) {
      p.error = fmt::format("{} -> {}: not in the store yet (allpairs --resume computes it)", store.shapes[a].name,
                            store.shapes[b].name);
    } else if (!record->ok) {
      p.error = fmt::format("{} -> {}: its stored correspondence failed: {}", store.shapes[a].name, store.shapes[b].name,
                            record->error);
    } else {
      p.correspondence = stored_correspondence(*record, a);
      p.prepared = workers::prepare_blend_pair(p.source_graph, p.target_graph, p.correspondence, parameters);
      p.error = p.prepared.plan ? "" : p.prepared.error;
    }
    if (!p.error.empty()) {
      p.prepared.plan.reset();
      p.prepared.error = p.error;
      ++unusable;
      if (session.is_master()) spdlog::warn("{}; its {} paths are recorded as failed", p.error, o.paths);
    }
    pairs.push_back(std::move(p));
  }
  const fs::path run_dir = o.results / storage::schema::kBlendRunsDir / o.run;

  std::optional<storage::BlendStore> blend_store;
  scheduler::ShardPlan plan;
  int status = 0;
  if (session.is_master()) {
    try {
      storage::BlendManifest m = make_blend_run_manifest(parameters.options.plan, o.seed, o.paths, o.inbetweens, o.distinct);
      m.pair_selection = fmt::format("blends {} --pairs {}", o.results.string(), o.pairs);
      for (const BlendsPair& p : pairs)
        m.pairs.push_back(make_blend_pair_manifest(m, p.source_graph, store.shapes[p.source].source_path, p.target_graph,
                                                   store.shapes[p.target].source_path, p.correspondence, "store",
                                                   p.prepared.plan.get(), p.error));
      blend_store.emplace(storage::BlendStore::open(run_dir, std::move(m), o.resume));
      for (const auto& lost : blend_store->lost())
        spdlog::warn("{}: {}; its {} paths are computed again", lost.file, lost.reason, lost.records);
      std::vector<std::uint64_t> pending_tasks;
      for (std::uint64_t t = 0; t < blend_store->task_total(); ++t)
        if (!blend_store->is_committed(t)) pending_tasks.push_back(t);
      plan = scheduler::make_shard_plan(pending_tasks, blend_store->task_total(), 1);
    } catch (...) {
      status = 1;
      (void)session.broadcast(status);
      throw;
    }
  }
  if (session.broadcast(status) != 0) throw StoreError("rank 0 could not open the blend run (see its message)");
  if (session.is_master())
    spdlog::info("blends {}: {} pairs ({} unusable) x {} paths x {} in-betweens = {} tasks, {} committed before; run {}",
                 o.results.string(), pairs.size(), unusable, o.paths, o.inbetweens, blend_store->task_total(),
                 blend_store->committed_count(), run_dir.string());

  const scheduler::TaskFunction task = [&](std::uint64_t k) {
    const workers::BlendTask t = workers::blend_task_at(TaskId(k), o.paths);
    const workers::BlendPathRecord r = workers::run_blend_task(t, pairs[t.pair].prepared, parameters);
    const storage::BlendRecord record =
        r.ok ? storage::make_blend_record(t.pair, r.path) : storage::failed_blend_record(t.pair, t.path, r.seed, r.error);
    return scheduler::TaskOutcome{k, r.ok, r.error, storage::encode_blend_record(record), r.seconds};
  };
  const scheduler::CommitSink sink = [&](std::vector<scheduler::TaskOutcome>&& batch) {
    std::vector<storage::TaskRecord> records;
    for (auto& outcome : batch) records.push_back({outcome.task, std::move(outcome.record), outcome.seconds});
    blend_store->commit(std::move(records));
  };
  scheduler::DispatchOptions options;
  options.threads = o.threads;
  options.commit_tasks = o.batch_paths;
  options.commit_seconds = o.batch_seconds;
  options.progress = {
      .is_tty = scheduler::ProgressReporter::stderr_is_tty(), .quiet = global.log_level == "off", .unit = "paths"};
  const scheduler::RunSummary run = scheduler::run_tasks(session, plan, session.is_master() ? blend_store->committed_count() : 0,
                                                         task, session.is_master() ? sink : scheduler::CommitSink{}, options);
  if (!session.is_master()) return kExitOk;
  if (run.interrupted) {
    spdlog::warn("interrupted: {} paths committed; rerun with --resume to finish", run.tasks_before + run.tasks_done);
    return kExitTempFail;
  }
  // Consolidation, pair by pair; the per-pair figures are gathered on the way.
  struct PairFigures {
    std::size_t kept = 0, sampled = 0, failed = 0;
    std::int64_t best = -1;
    double best_score = 0.0;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> distinct;
  };
  std::vector<PairFigures> figures(pairs.size());
  const auto consolidate_start = std::chrono::steady_clock::now();
  const double consolidate_cpu_start = process_cpu_seconds();
  // Consolidation runs on the run's threads (the selections of a few pairs and the deflate of the
  // graph texts in parallel); blends.h5 has the same bytes at any thread count. Under mpirun the
  // other ranks of rank 0's node are done by now, so their threads are rank 0's for it.
  const scheduler::LocalExecutor consolidate_executor(o.threads == 0 ? 0
                                                                     : o.threads * static_cast<std::size_t>(session.node_size()));
  const storage::ParallelFor parallel = [&consolidate_executor](std::size_t count, const std::function<void(std::size_t)>& body) {
    consolidate_executor.for_each_index(count, body);
  };
  const storage::BlendSelector select = [&](std::uint32_t q, const std::vector<storage::BlendRecord>& records) {
    storage::BlendSelection s = select_from_records(records, o.distinct);
    PairFigures& f = figures[q];  // one pair per call: calls for different pairs may run at once
    for (const auto& r : records) {
      f.kept += r.kept;
      f.sampled += r.sampled;
      f.failed += r.ok ? 0 : 1;
    }
    if (!s.ranking.empty()) {
      f.best = s.ranking.front();
      for (const auto& r : records)
        if (r.path == s.ranking.front()) f.best_score = r.score;
    }
    f.distinct = s.distinct;
    return s;
  };
  blend_store->consolidate(select, parallel);
  const double consolidate_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - consolidate_start).count();
  const double consolidate_cpu_seconds = process_cpu_seconds() - consolidate_cpu_start;
  // Rank 0's peak now includes consolidation (run.peak_rss_mb was gathered when the paths were done).
  std::vector<double> peak_rss = run.peak_rss_mb;
  if (!peak_rss.empty()) peak_rss[0] = std::max(peak_rss[0], scheduler::peak_rss_mb());
  std::size_t kept = 0, sampled = 0, failed = 0;
  for (const PairFigures& f : figures) {
    kept += f.kept;
    sampled += f.sampled;
    failed += f.failed;
  }
  std::error_code ec;
  const auto file_bytes = fs::file_size(run_dir / storage::schema::kBlendsFile, ec);
  const double paths_per_second = run.wall_seconds > 0 ? static_cast<double>(run.tasks_done) / run.wall_seconds : 0.0;
  if (global.json) {
    nlohmann::json j;
    j["run"] = run_dir.string();
    j["file"] = (run_dir / storage::schema::kBlendsFile).string();
    j["pairs"] = pairs.size();
    j["pairs_unusable"] = unusable;
    j["seed"] = o.seed;
    j["paths_total"] = blend_store->task_total();
    j["paths_done"] = run.tasks_done;
    j["paths_before"] = run.tasks_before;
    j["paths_failed"] = failed;
    j["inbetweens_sampled"] = sampled;
    j["inbetweens_kept"] = kept;
    j["wall_seconds"] = run.wall_seconds;
    j["store_seconds"] = run.store_seconds;
    j["store_cpu_seconds"] = run.store_cpu_seconds;
    j["store_wait_seconds"] = run.store_wait_seconds;
    j["consolidate_seconds"] = consolidate_seconds;
    j["consolidate_cpu_seconds"] = consolidate_cpu_seconds;
    j["process_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - process_start).count();
    j["process_cpu_seconds"] = process_cpu_seconds();
    j["paths_per_second"] = paths_per_second;
    j["peak_rss_mb"] = peak_rss;
    j["blends_bytes"] = ec ? 0 : file_bytes;
    j["threads_per_rank"] = run.threads_per_rank;
    j["ranks"] = run.ranks;
    j["per_pair"] = nlohmann::json::array();
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      nlohmann::json jp{{"source", store.shapes[pairs[q].source].name},
                        {"target", store.shapes[pairs[q].target].name},
                        {"kept", figures[q].kept},
                        {"failed", figures[q].failed},
                        {"best_path", figures[q].best},
                        {"distinct", nlohmann::json::array()}};
      if (!pairs[q].error.empty()) jp["error"] = pairs[q].error;
      for (const auto& [p, i] : figures[q].distinct) jp["distinct"].push_back({{"path", p}, {"index", i}});
      j["per_pair"].push_back(std::move(jp));
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "blends {}: {} pairs ({} unusable), {} paths ({} this run, {} failed), {} of {} in-betweens kept, {:.2f} s on {} "
        "rank(s) x {} thread(s), {:.1f} paths/s\n",
        o.results.string(), pairs.size(), unusable, blend_store->task_total(), run.tasks_done, failed, kept, sampled,
        run.wall_seconds, run.ranks, run.threads_per_rank, paths_per_second);
    for (std::size_t q = 0; q < std::min<std::size_t>(pairs.size(), 20); ++q) {
      const PairFigures& f = figures[q];
      std::string distinct;
      for (const auto& [p, i] : f.distinct) distinct += fmt::format(" ({}, {})", p, i);
      std::cout << fmt::format("  {} -> {}: ", store.shapes[pairs[q].source].name, store.shapes[pairs[q].target].name);
      if (!pairs[q].error.empty())
        std::cout << "failed: " << pairs[q].error << "\n";
      else
        std::cout << fmt::format("{} kept, best path {} ({:.3f}), distinct{}\n", f.kept, f.best, f.best_score, distinct);
    }
    if (pairs.size() > 20)
      std::cout << fmt::format("  … and {} more pairs (`topomorph store info` lists them)\n", pairs.size() - 20);
    std::cout << fmt::format("  run: {}\n", (run_dir / storage::schema::kBlendsFile).string());
  }
  return failed > 0 ? kExitSomePathsFailed : kExitOk;
}

}  // namespace

void add_blends_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<BlendsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "blends", "Blend many pairs of an all-pairs store with their stored correspondences, into RESULTS/blends/RUN");
  cmd->add_option("results", o->results, "Result store folder (allpairs --out)")->required();
  cmd->add_option("--pairs", o->pairs,
                  "nearest:K (each shape with its K nearest by the covered distance of `store nearest`, unordered, "
                  "deduplicated), all, or a FILE of lines `SOURCE TARGET`")
      ->capture_default_str();
  cmd->add_option("--run", o->run, "Run name: the run folder is RESULTS/blends/NAME")->capture_default_str();
  cmd->add_option("--paths", o->paths, "Paths N per pair (0 default schedule, 1 reversed, the rest seeded random orders)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20));
  cmd->add_option("--inbetweens", o->inbetweens, "In-betweens b* sampled per path")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 16));
  cmd->add_option("-k,--distinct", o->distinct, "Distinct in-betweens k marked per pair (k-medoids over its kept ones)");
  cmd->add_option("--seed", o->seed, "Run seed; path p of pair q is sampled with task_seed(seed, q * N + p)");
  cmd->add_option("--threads", o->threads, "oneTBB threads per process (0 = every core this process may use)");
  cmd->add_flag("--resume", o->resume, "Continue an interrupted run (committed paths are skipped)");
  cmd->add_option("--batch-paths", o->batch_paths, "Paths per committed batch (at most)")->check(CLI::PositiveNumber);
  cmd->add_option("--batch-seconds", o->batch_seconds, "Commit a non-empty batch at least this often");
  cmd->footer(examples({"topomorph blends chairs.results --pairs nearest:2 --paths 20 --inbetweens 20",
                        "topomorph blends chairs.results --pairs pairs.txt --run picked --seed 3",
                        "mpirun -np 16 topomorph blends chairs.results --pairs all --paths 100 --threads 1",
                        "topomorph blends chairs.results --pairs nearest:2 --resume   # after a crash or Ctrl-C (exit 75)"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return blends_action(*o, global); }; });
}

}  // namespace topomorph::engine
