// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph allpairs --collection DIR --out RESULTS` — every pair of a collection, across
// oneTBB threads and (under mpirun) MPI ranks, into the HDF5 result store.
#include "engine/cli/allpairs_command.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "core/common/pair_index.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "engine/cli/geotopo_flags.h"
#include "scheduler/interrupt.h"
#include "scheduler/local_executor.h"
#include "scheduler/mpi_session.h"
#include "scheduler/progress.h"
#include "storage/allpairs_store.h"
#include "storage/native_graph.h"
#include "storage/shape_io.h"
#include "workers/correspondence_parameters.h"
#include "workers/prepared_shapes.h"

namespace topomorph::engine {
namespace fs = std::filesystem;

storage::PairRecord to_pair_record(const workers::CorrespondenceRecord& record) {
  using storage::schema::MatchKind;
  storage::PairRecord r;
  r.source = record.source.value;
  r.target = record.target.value;
  r.ok = record.ok;
  r.error = record.error;
  if (!record.ok) return r;  // a failed pair keeps NaN energies and no correspondence
  r.reversed = record.reversed;
  r.target_turns = static_cast<std::uint8_t>(record.target_quarter_turns & 3);
  r.energy = record.energy;
  r.energy_forward = record.energy_forward;
  r.energy_backward = record.energy_backward;
  r.deformation = record.terms.deformation;
  r.connectivity = record.terms.connectivity;
  r.split = record.terms.split;
  const auto& matches = record.correspondence.matches;
  for (std::size_t m = 0; m < matches.size(); ++m) {
    const PartMatch& match = matches[m];
    const std::size_t k = match.source.size(), t = match.target.size();
    const MatchKind kind = (k == 0 || t == 0)   ? MatchKind::ToNothing
                           : (k == 1 && t == 1) ? MatchKind::OneToOne
                           : k == 1             ? MatchKind::Split
                           : t == 1             ? MatchKind::Merge
                                                : MatchKind::ManyToMany;
    // A cut's pieces index the many side: the targets of a split, the sources of a merge.
    const bool cut = match.split == SplitForm::Cut && !match.pieces.empty();
    const std::vector<PartId> none{PartId()};  // PartId() is invalid: kNoPart on disk
    const auto& sources = k == 0 ? none : match.source;
    const auto& targets = t == 0 ? none : match.target;
    for (std::size_t a = 0; a < sources.size(); ++a)
      for (std::size_t b = 0; b < targets.size(); ++b) {
        storage::schema::PartPairRow row;
        row.match = static_cast<std::uint32_t>(m);
        row.source_part = sources[a].is_valid() ? sources[a].value : storage::schema::kNoPart;
        row.target_part = targets[b].is_valid() ? targets[b].value : storage::schema::kNoPart;
        row.kind = static_cast<std::uint8_t>(kind);
        row.origin = static_cast<std::uint8_t>(match.origin);
        row.split = static_cast<std::uint8_t>(match.split);
        if (cut) {
          const std::size_t many = kind == MatchKind::Merge ? a : b;
          if (many < match.pieces.size()) row.piece = match.pieces[many];
        }
        r.part_pairs.push_back(row);
      }
  }
  for (const PartId& p : record.unmatched_source) r.unmatched.push_back({0, p.value});
  for (const PartId& p : record.unmatched_target) r.unmatched.push_back({1, p.value});
  return r;
}

namespace {

storage::AllPairsManifest make_manifest(const storage::ShapeCollection& c, const workers::CorrespondenceParameters& parameters) {
  storage::AllPairsManifest m;
  m.method = workers::to_string(parameters.method);
  m.seed = parameters.seed;
  m.parameters = workers::describe_parameters(parameters);
  m.tool_version = TOPOMORPH_VERSION;
  for (std::size_t i = 0; i < c.graphs.size(); ++i)
    m.shapes.push_back({c.graphs[i].name, c.paths[i], storage::format_native_graph(c.graphs[i]),
                        static_cast<std::uint32_t>(c.graphs[i].part_count())});
  m.skipped = c.skipped;
  return m;
}

nlohmann::json summary_json(const AllPairsSummary& summary, const fs::path& out) {
  const scheduler::RunSummary& s = summary.run;
  nlohmann::json j;
  j["store"] = out.string();
  j["pairs_total"] = s.tasks_total;
  j["pairs_before"] = s.tasks_before;
  j["pairs_done"] = s.tasks_done;
  j["pairs_failed"] = s.tasks_failed;
  j["pairs_committed"] = s.tasks_before + s.tasks_done;
  j["wall_seconds"] = s.wall_seconds;
  j["pairs_per_second"] = s.wall_seconds > 0 ? static_cast<double>(s.tasks_done) / s.wall_seconds : 0.0;
  j["store_seconds"] = s.store_seconds;
  j["consolidate_seconds"] = summary.consolidate_seconds;
  double compute = 0;
  for (double x : s.task_seconds) compute += x;
  j["compute_seconds"] = compute;
  j["pair_seconds"] = {{"p50", scheduler::percentile(s.task_seconds, 50)},
                       {"p90", scheduler::percentile(s.task_seconds, 90)},
                       {"p99", scheduler::percentile(s.task_seconds, 99)},
                       {"max", scheduler::percentile(s.task_seconds, 100)}};
  j["ranks"] = s.ranks;
  j["threads_per_rank"] = s.threads_per_rank;
  j["interrupted"] = s.interrupted;
  j["peak_rss_mb"] = s.peak_rss_mb;
  j["failures"] = s.failures;
  j["shape_preparations"] = summary.shape_preparations;
  j["prepared_shapes_peak_mb"] = summary.prepared_peak_mb;
  j["recomputed_batches"] = nlohmann::json::array();
  for (const auto& lost : summary.lost) j["recomputed_batches"].push_back({{"file", lost.file}, {"reason", lost.reason}});
  return j;
}

void print_summary(const AllPairsSummary& summary, const fs::path& out, bool json) {
  if (json) {
    std::cout << summary_json(summary, out).dump(2) << "\n";
    return;
  }
  const scheduler::RunSummary& s = summary.run;
  const double rate = s.wall_seconds > 0 ? static_cast<double>(s.tasks_done) / s.wall_seconds : 0.0;
  std::cout << fmt::format("all-pairs {}: {} of {} pairs committed ({} this run, {} failed{})\n",
                           s.interrupted ? "interrupted" : "done", s.tasks_before + s.tasks_done, s.tasks_total, s.tasks_done,
                           s.tasks_failed, s.tasks_before > 0 ? fmt::format(", {} from before", s.tasks_before) : "");
  std::cout << fmt::format("  wall {:.2f} s, {:.2f} pairs/s on {} rank(s) × {} thread(s); store {:.3f} s ({:.1f}% of wall)\n",
                           s.wall_seconds, rate, s.ranks, s.threads_per_rank, s.store_seconds,
                           s.wall_seconds > 0 ? 100.0 * s.store_seconds / s.wall_seconds : 0.0);
  std::cout << fmt::format("  per pair: p50 {:.4f} s, p90 {:.4f} s, p99 {:.4f} s, max {:.4f} s\n",
                           scheduler::percentile(s.task_seconds, 50), scheduler::percentile(s.task_seconds, 90),
                           scheduler::percentile(s.task_seconds, 99), scheduler::percentile(s.task_seconds, 100));
  std::string rss;
  for (double mb : s.peak_rss_mb) rss += fmt::format("{}{:.0f}", rss.empty() ? "" : ", ", mb);
  std::cout << fmt::format("  peak memory per rank: {} MiB; shapes prepared on rank 0: {} (peak {} MiB)\n", rss,
                           summary.shape_preparations, summary.prepared_peak_mb);
  for (const auto& lost : summary.lost) std::cout << fmt::format("  recomputed the pairs of {} ({})\n", lost.file, lost.reason);
  for (std::size_t k = 0; k < std::min<std::size_t>(s.failures.size(), 3); ++k)
    std::cout << "  failed: " << s.failures[k] << "\n";
  std::cout << fmt::format("  store: {}\n", out.string());
}

}  // namespace

AllPairsSummary run_allpairs(const AllPairsOptions& o, const scheduler::MpiSession& session, bool quiet) {
  TOPOMORPH_CHECK(o.shard_size >= 1, "--shard-size must be at least 1");
  workers::CorrespondenceParameters parameters;
  parameters.method = workers::parse_match_method(o.method);
  parameters.seed = o.seed;
  parameters.geotopo = o.geotopo;

  // Every rank reads the shapes itself (shared read-only by its threads); only rank 0 logs.
  // A rank that cannot read the collection (another node's view of a shared folder) must not leave
  // the others waiting: every rank learns whether all of them succeeded.
  storage::ShapeCollection collection;
  std::exception_ptr load_error;
  try {
    collection = storage::read_shape_collection(o.collection, o.skip_bad, 2, {.allow_outside_meshes = o.allow_outside_meshes});
    if (session.is_master())
      for (const auto& s : collection.skipped) spdlog::warn("skipping {} (--skip-bad): {}", s.path, s.reason);
  } catch (...) {
    load_error = std::current_exception();
  }
  if (!session.all(load_error == nullptr)) {
    if (load_error) std::rethrow_exception(load_error);
    throw MissingInput(fmt::format("{}: another rank could not read the collection (see its message)", o.collection.string()));
  }
  const std::uint64_t n = collection.graphs.size();

  std::optional<storage::AllPairsStore> store;
  scheduler::ShardPlan plan;
  AllPairsSummary summary;
  int status = 0;
  if (session.is_master()) {
    try {
      store.emplace(storage::AllPairsStore::open(o.out, make_manifest(collection, parameters), o.resume));
      summary.lost = store->lost();
      for (const auto& lost : summary.lost)
        spdlog::warn("{}: {}; its {} pairs are computed again", lost.file, lost.reason, lost.records);
      std::vector<std::uint32_t> parts;
      for (const auto& g : collection.graphs) parts.push_back(static_cast<std::uint32_t>(g.part_count()));
      plan = scheduler::make_all_pairs_plan(parts, {.shard_size = o.shard_size, .limit_pairs = o.limit_pairs},
                                            [&](std::uint64_t k) { return store->is_committed(k); });
    } catch (...) {
      status = 1;
      (void)session.broadcast(status);
      throw;
    }
  }
  if (session.broadcast(status) != 0) throw StoreError("rank 0 could not open the result store (see its message)");
  if (session.is_master()) {
    spdlog::info("{} shapes, {} pairs: {} committed before, {} to compute in {} shards; {} rank(s), method {}, seed {}", n,
                 plan.task_total, store->committed_count(), plan.task_planned, plan.shards.size(), session.size(), o.method,
                 o.seed);
  }

  // Each rank prepares a shape once, the first time one of its pairs needs it.
  workers::PreparedShapeCache cache(collection.graphs, parameters, o.shape_cache_mb << 20);
  const scheduler::TaskFunction task = [&](std::uint64_t k) {
    const auto [i, j] = pair_at(k, n);
    const workers::CorrespondenceTask t{TaskId(k), ShapeId(i), ShapeId(j)};
    const workers::CorrespondenceRecord record =
        o.reuse_prepared_shapes ? workers::run_correspondence_task(t, *cache.get(ShapeId(i)), *cache.get(ShapeId(j)), parameters)
                                : workers::run_correspondence_task(t, collection.graphs[i], collection.graphs[j], parameters);
    return scheduler::TaskOutcome{k, record.ok, record.error, storage::encode_pair_record(to_pair_record(record)), 0.0};
  };
  const scheduler::CommitSink sink = [&](std::vector<scheduler::TaskOutcome>&& batch) {
    std::vector<storage::TaskRecord> records;
    records.reserve(batch.size());
    for (auto& outcome : batch) records.push_back({outcome.task, std::move(outcome.record), outcome.seconds});
    store->commit(std::move(records));
  };
  scheduler::DispatchOptions options;
  options.threads = o.threads;
  options.commit_tasks = o.batch_pairs;
  options.commit_seconds = o.batch_seconds;
  options.progress = {.is_tty = scheduler::ProgressReporter::stderr_is_tty(), .quiet = quiet, .unit = "pairs"};
  try {
    summary.run = scheduler::run_tasks(session, plan, session.is_master() ? store->committed_count() : 0, task,
                                       session.is_master() ? sink : scheduler::CommitSink{}, options);
    if (session.is_master() && !summary.run.interrupted) {
      const auto t0 = std::chrono::steady_clock::now();
      store->consolidate({summary.run.wall_seconds, static_cast<std::uint32_t>(summary.run.ranks),
                          static_cast<std::uint32_t>(summary.run.threads_per_rank)});
      summary.consolidate_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      summary.run.store_seconds += summary.consolidate_seconds;
      summary.run.wall_seconds += summary.consolidate_seconds;
    }
    const auto stats = cache.stats();
    summary.shape_preparations = stats.preparations;
    summary.prepared_peak_mb = stats.peak_bytes >> 20;
    return summary;
  } catch (...) {
    if (!session.is_active() || session.size() == 1) throw;
    // Mid-run, the other ranks are waiting on this one: report here, then end the whole job
    // (committed batches are safe; rerun with --resume).
    const char* kind = "error";
    const int code = exit_code_for_current_exception(&kind);
    try {
      throw;
    } catch (const std::exception& e) {
      spdlog::error("rank {}: {}: {}", session.rank(), kind, e.what());
    } catch (...) {
      spdlog::error("rank {}: {}", session.rank(), kind);
    }
    session.abort(code);
  }
}

namespace {

int allpairs_action(const AllPairsOptions& o, const GlobalOptions& global) {
  const scheduler::MpiSession session;
  scheduler::install_interrupt_handlers();
  if (!session.is_master()) spdlog::set_level(spdlog::level::warn);  // rank 0 speaks for the job
  // Errors before the dispatch reach every rank alike (collective checks), so each exits normally.
  const AllPairsSummary summary = run_allpairs(o, session, global.log_level == "off");
  if (!session.is_master()) return kExitOk;
  print_summary(summary, o.out, global.json);
  if (summary.run.interrupted) {
    spdlog::warn("interrupted: {} pairs committed; rerun with --resume to finish",
                 summary.run.tasks_before + summary.run.tasks_done);
    return kExitTempFail;
  }
  if (summary.run.tasks_failed > 0) {
    spdlog::warn("{} pairs failed (recorded in the store with their messages)", summary.run.tasks_failed);
    return kExitSomePairsFailed;
  }
  return kExitOk;
}

}  // namespace

void add_allpairs_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<AllPairsOptions>();
  CLI::App* cmd = app.add_subcommand("allpairs", "Correspond every pair of a shape collection into an HDF5 result store");
  cmd->add_option(
         "--collection", o->collection,
         "Folder searched recursively for shape files (.xml, .json); a collection.json path names its folder (its content "
         "is not read: the store fingerprints the shapes themselves)")
      ->required();
  cmd->add_option("--out", o->out, "Result store folder (created; see README, \"Result store\")")->required();
  cmd->add_option("--threads", o->threads, "oneTBB threads per process (0 = every core this process may use)")
      ->check(thread_count());
  cmd->add_option("--shard-size", o->shard_size, "Pairs per unit of dispatch")->check(count_in(1));
  cmd->add_flag("--resume", o->resume, "Continue an interrupted run in the same store (committed pairs are skipped)");
  cmd->add_option("--seed", o->seed, "Run seed; a pair's randomness derives from it and the pair alone");
  cmd->add_option("--method", o->method, "Matcher")->check(CLI::IsMember({"geotopo", "baseline"}));
  cmd->add_option("--limit-pairs", o->limit_pairs, "Only the first N pairs (canonical order (0,1), (0,2), ...); 0 = all");
  cmd->add_flag("--skip-bad", o->skip_bad, "Leave unreadable shape files out (recorded in the store) instead of stopping");
  cmd->add_option("--batch-pairs", o->batch_pairs, "Pairs per committed batch file (at most)")->check(count_in(1));
  cmd->add_option("--batch-seconds", o->batch_seconds, "Commit a non-empty batch at least this often (seconds)")
      ->check(finite_in(0.01, 86400));
  cmd->add_option("--shape-cache-mb", o->shape_cache_mb,
                  "Memory bound of the prepared shapes each rank keeps (0 = unbounded; results never depend on it)");
  add_geotopo_flags(cmd, o->geotopo);
  cmd->footer(
      examples({"topomorph allpairs --collection chairs/ --out chairs.results --method baseline",
                "mpirun -np 4 --bind-to none topomorph allpairs --collection chairs/ --out chairs-mpi.results --threads 2",
                "topomorph allpairs --collection chairs/ --out chairs.results --resume   # after a crash or Ctrl-C (exit 75)",
                "topomorph allpairs --collection chairs/ --out chairs-nosym.results --no-symmetry   # the matcher's flags are "
                "recorded; --resume refuses others"}));
  cmd->callback([o, &global, &action] {
    action = [o, &global] {
      o->allow_outside_meshes = global.allow_outside_meshes;
      return allpairs_action(*o, global);
    };
  });
}

}  // namespace topomorph::engine
