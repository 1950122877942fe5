// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph allpairs COLLECTION --out RESULTS` — every pair of a collection, across
// oneTBB threads and (under mpirun) MPI ranks, into the HDF5 result store.
#include "engine/cli/allpairs_command.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "engine/cli/command.h"
#include "engine/cli/exit_codes.h"
#include "engine/cli/geotopo_flags.h"
#include "scheduler/interrupt.h"
#include "scheduler/local_executor.h"
#include "scheduler/mpi_session.h"
#include "scheduler/pair_result.h"
#include "scheduler/progress.h"
#include "storage/native_graph.h"
#include "storage/shape_io.h"
#include "workers/correspondence_parameters.h"

namespace topomorph::engine {
namespace fs = std::filesystem;

std::vector<fs::path> find_shape_files(const fs::path& collection) {
  std::error_code ec;
  fs::path dir = collection;
  if (fs::is_regular_file(dir, ec)) dir = dir.parent_path();  // a collection spec (collection.json): its folder
  if (!fs::is_directory(dir, ec)) throw MissingInput(collection.string() + ": no such collection folder");
  std::map<std::string, fs::path> by_name;
  std::vector<fs::path> files;
  for (fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end; it != end;
       it.increment(ec)) {
    if (ec) throw MissingInput(dir.string() + ": cannot list (" + ec.message() + ")");
    const fs::path& p = it->path();
    if (p.filename().string().starts_with(".")) {
      if (it->is_directory(ec)) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file(ec) || !storage::is_shape_file(p) || p.filename() == "collection.json") continue;
    files.push_back(p);
  }
  std::sort(files.begin(), files.end());
  std::vector<fs::path> out;
  for (const fs::path& p : files) {
    const std::string name = p.stem().string();
    const auto [it, inserted] = by_name.emplace(name, p);
    if (inserted) continue;
    // The same shape in both formats beside each other (as `generate` may write): the XML wins.
    if (it->second.parent_path() == p.parent_path() && it->second.extension() != p.extension()) {
      if (p.extension() == ".xml") it->second = p;
      continue;
    }
    throw InvalidInput(fmt::format("duplicate shape name '{}': {} and {} (shape names are file stems and must be unique)", name,
                                   it->second.string(), p.string()));
  }
  for (const auto& [name, path] : by_name) out.push_back(path);  // ordered by name: ids do not depend on folders
  if (out.empty()) throw MissingInput(dir.string() + ": no shape files (.xml, .json) in the collection");
  return out;
}

LoadedCollection load_collection(const fs::path& collection, bool skip_bad, bool log) {
  LoadedCollection c;
  const auto files = find_shape_files(collection);
  std::vector<std::string> bad;
  for (const fs::path& file : files) {
    try {
      c.graphs.push_back(storage::read_shape(file));
      c.paths.push_back(file.string());
    } catch (const Error& e) {
      bad.push_back(e.what());
      if (skip_bad) {
        c.skipped.push_back({file.string(), e.what()});
        if (log) spdlog::warn("skipping {} (--skip-bad): {}", file.string(), e.what());
      }
    }
  }
  if (!bad.empty() && !skip_bad) {
    std::string text = fmt::format(
        "{} of {} shape files cannot be read (nothing was computed; --skip-bad leaves them out):", bad.size(), files.size());
    for (const auto& b : bad) text += "\n  " + b;
    throw FormatError(text);
  }
  if (c.graphs.size() < 2) throw InvalidInput(collection.string() + ": fewer than two readable shapes; nothing to pair");
  return c;
}

storage::RunManifest make_manifest(const LoadedCollection& c, const workers::CorrespondenceParameters& parameters) {
  storage::RunManifest m;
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

nlohmann::json summary_json(const scheduler::RunSummary& s, const fs::path& out) {
  nlohmann::json j;
  j["store"] = out.string();
  j["pairs_total"] = s.pairs_total;
  j["pairs_before"] = s.pairs_before;
  j["pairs_done"] = s.pairs_done;
  j["pairs_failed"] = s.pairs_failed;
  j["pairs_committed"] = s.pairs_before + s.pairs_done;
  j["wall_seconds"] = s.wall_seconds;
  j["pairs_per_second"] = s.wall_seconds > 0 ? static_cast<double>(s.pairs_done) / s.wall_seconds : 0.0;
  j["store_seconds"] = s.store_seconds;
  j["consolidate_seconds"] = s.consolidate_seconds;
  double compute = 0;
  for (double x : s.pair_seconds) compute += x;
  j["compute_seconds"] = compute;
  j["pair_seconds"] = {{"p50", scheduler::percentile(s.pair_seconds, 50)},
                       {"p90", scheduler::percentile(s.pair_seconds, 90)},
                       {"p99", scheduler::percentile(s.pair_seconds, 99)},
                       {"max", scheduler::percentile(s.pair_seconds, 100)}};
  j["ranks"] = s.ranks;
  j["threads_per_rank"] = s.threads_per_rank;
  j["interrupted"] = s.interrupted;
  j["peak_rss_mb"] = s.peak_rss_mb;
  j["failures"] = s.failures;
  return j;
}

void print_summary(const scheduler::RunSummary& s, const fs::path& out, bool json) {
  if (json) {
    std::cout << summary_json(s, out).dump(2) << "\n";
    return;
  }
  const double rate = s.wall_seconds > 0 ? static_cast<double>(s.pairs_done) / s.wall_seconds : 0.0;
  std::cout << fmt::format("all-pairs {}: {} of {} pairs committed ({} this run, {} failed{})\n",
                           s.interrupted ? "interrupted" : "done", s.pairs_before + s.pairs_done, s.pairs_total, s.pairs_done,
                           s.pairs_failed, s.pairs_before > 0 ? fmt::format(", {} from before", s.pairs_before) : "");
  std::cout << fmt::format("  wall {:.2f} s, {:.2f} pairs/s on {} rank(s) × {} thread(s); store {:.3f} s ({:.1f}% of wall)\n",
                           s.wall_seconds, rate, s.ranks, s.threads_per_rank, s.store_seconds,
                           s.wall_seconds > 0 ? 100.0 * s.store_seconds / s.wall_seconds : 0.0);
  std::cout << fmt::format("  per pair: p50 {:.4f} s, p90 {:.4f} s, p99 {:.4f} s, max {:.4f} s\n",
                           scheduler::percentile(s.pair_seconds, 50), scheduler::percentile(s.pair_seconds, 90),
                           scheduler::percentile(s.pair_seconds, 99), scheduler::percentile(s.pair_seconds, 100));
  std::string rss;
  for (double mb : s.peak_rss_mb) rss += fmt::format("{}{:.0f}", rss.empty() ? "" : ", ", mb);
  std::cout << fmt::format("  peak memory per rank: {} MiB\n", rss);
  for (std::size_t k = 0; k < std::min<std::size_t>(s.failures.size(), 3); ++k)
    std::cout << "  failed: " << s.failures[k] << "\n";
  std::cout << fmt::format("  store: {}\n", out.string());
}

scheduler::RunSummary run_allpairs(const AllPairsOptions& o, const scheduler::MpiSession& session, bool quiet) {
  TOPOMORPH_CHECK(o.shard_size >= 1, "--shard-size must be at least 1");
  workers::CorrespondenceParameters parameters;
  parameters.method = workers::parse_match_method(o.method);
  parameters.seed = o.seed;
  parameters.geotopo = o.geotopo;

  // Every rank reads the shapes itself (shared read-only by its threads); only rank 0 logs.
  // A rank that cannot read the collection (another node's view of a shared folder) must not leave
  // the others waiting: every rank learns whether all of them succeeded.
  LoadedCollection collection;
  std::exception_ptr load_error;
  try {
    collection = load_collection(o.collection, o.skip_bad, session.is_master());
  } catch (...) {
    load_error = std::current_exception();
  }
  if (!session.all(load_error == nullptr)) {
    if (load_error) std::rethrow_exception(load_error);
    throw MissingInput(fmt::format("{}: another rank could not read the collection (see its message)", o.collection.string()));
  }
  const std::uint64_t n = collection.graphs.size();

  std::optional<storage::ResultStore> store;
  scheduler::ShardPlan plan;
  int status = 0;
  std::string failure;
  if (session.is_master()) {
    try {
      store.emplace(storage::ResultStore::open(o.out, make_manifest(collection, parameters), o.resume));
      plan = scheduler::make_shard_plan(
          [&] {
            std::vector<std::uint32_t> parts;
            for (const auto& g : collection.graphs) parts.push_back(static_cast<std::uint32_t>(g.part_count()));
            return parts;
          }(),
          {.shard_size = o.shard_size, .limit_pairs = o.limit_pairs}, [&](std::uint64_t k) { return store->is_committed(k); });
    } catch (...) {
      status = 1;
      (void)session.broadcast(status);
      throw;
    }
  }
  if (session.broadcast(status) != 0) throw StoreError("rank 0 could not open the result store (see its message)");
  if (session.is_master()) {
    spdlog::info("{} shapes, {} pairs: {} committed before, {} to compute in {} shards; {} rank(s), method {}, seed {}", n,
                 plan.pair_total, store->committed_count(), plan.pair_planned, plan.shards.size(), session.size(), o.method,
                 o.seed);
  }

  const scheduler::PairRunner runner = [&](std::uint64_t k, std::uint32_t i, std::uint32_t j) {
    const workers::CorrespondenceTask task{TaskId(static_cast<std::uint32_t>(k)), ShapeId(i), ShapeId(j)};
    return scheduler::to_pair_result(
        workers::run_correspondence_task(task, collection.graphs[i], collection.graphs[j], parameters));
  };
  scheduler::DispatchOptions options;
  options.threads = o.threads;
  options.commit_pairs = o.batch_pairs;
  options.commit_seconds = o.batch_seconds;
  options.progress = {.is_tty = scheduler::ProgressReporter::stderr_is_tty(), .quiet = quiet};
  try {
    return scheduler::run_all_pairs(session, store ? &*store : nullptr, plan, n, runner, options);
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
  const scheduler::RunSummary summary = run_allpairs(o, session, global.log_level == "off");
  if (!session.is_master()) return kExitOk;
  print_summary(summary, o.out, global.json);
  if (summary.interrupted) {
    spdlog::warn("interrupted: {} pairs committed; rerun with --resume to finish", summary.pairs_before + summary.pairs_done);
    return kExitTempFail;
  }
  if (summary.pairs_failed > 0) {
    spdlog::warn("{} pairs failed (recorded in the store with their messages)", summary.pairs_failed);
    return kExitSomePairsFailed;
  }
  return kExitOk;
}

}  // namespace

void add_allpairs_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<AllPairsOptions>();
  CLI::App* cmd = app.add_subcommand("allpairs", "Correspond every pair of a shape collection into an HDF5 result store");
  cmd->add_option("collection", o->collection,
                  "Folder searched recursively for shape files (.xml, .json), or its collection.json")
      ->required();
  cmd->add_option("--out", o->out, "Result store folder (created; see README, \"Result store\")")->required();
  cmd->add_option("--threads", o->threads, "oneTBB threads per process (0 = every core this process may use)");
  cmd->add_option("--shard-size", o->shard_size, "Pairs per unit of dispatch")->check(CLI::PositiveNumber);
  cmd->add_flag("--resume", o->resume, "Continue an interrupted run in the same store (committed pairs are skipped)");
  cmd->add_option("--seed", o->seed, "Run seed; a pair's randomness derives from it and the pair alone");
  cmd->add_option("--method", o->method, "Matcher")->check(CLI::IsMember({"geotopo", "baseline"}));
  cmd->add_option("--limit-pairs", o->limit_pairs, "Only the first N pairs (canonical order (0,1), (0,2), ...); 0 = all");
  cmd->add_flag("--skip-bad", o->skip_bad, "Leave unreadable shape files out (recorded in the store) instead of stopping");
  cmd->add_option("--batch-pairs", o->batch_pairs, "Pairs per committed batch file (at most)")->check(CLI::PositiveNumber);
  cmd->add_option("--batch-seconds", o->batch_seconds, "Commit a non-empty batch at least this often");
  add_geotopo_flags(cmd, o->geotopo);
  cmd->footer(examples({"topomorph allpairs chairs/ --out chairs.results --method baseline",
                        "mpirun -np 4 --bind-to none topomorph allpairs chairs/ --out chairs.results --threads 2",
                        "topomorph allpairs chairs/ --out chairs.results --resume   # after a crash or Ctrl-C (exit 75)",
                        "topomorph allpairs chairs/ --out chairs-nosym.results --no-symmetry   # the matcher's flags are "
                        "recorded; --resume refuses others"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return allpairs_action(*o, global); }; });
}

}  // namespace topomorph::engine
