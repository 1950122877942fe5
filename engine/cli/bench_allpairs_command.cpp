// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph bench allpairs [--collection DIR]` — pairs/s at 1 vs 2 threads and 1 vs 2 MPI
// ranks in one go, the store's share of the run, and peak memory per rank.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "engine/cli/allpairs_command.h"
#include "engine/cli/bench_launch.h"
#include "engine/cli/command.h"
#include "engine/cli/geotopo_flags.h"
#include "scheduler/mpi_session.h"

namespace topomorph::engine {
namespace fs = std::filesystem;
namespace {

struct BenchOptions {
  std::string collection;
  std::string method = "baseline";
  std::uint64_t limit_pairs = 0;
  std::size_t shard_size = 4;
  std::string work;
  bool skip_mpi = false;
  bool skip_reuse_study = false;
  bool allow_outside_meshes = false;  ///< the global flag, handed to every run
  GeoTopoOptions geotopo;             ///< the GeoTopo flags, also handed to the mpirun runs
};

struct Measure {
  std::string label;
  double pairs_per_second = 0;
  double wall_seconds = 0;
  double store_seconds = 0;
  std::uint64_t pairs = 0;
  std::vector<double> peak_rss_mb;
};

const auto quote = shell_quote;

Measure measure_local(const BenchOptions& o, const fs::path& out, std::size_t threads, bool reuse_prepared_shapes = true) {
  AllPairsOptions a;
  a.reuse_prepared_shapes = reuse_prepared_shapes;
  a.collection = o.collection;
  a.out = out;
  a.threads = threads;
  a.shard_size = o.shard_size;
  a.method = o.method;
  a.limit_pairs = o.limit_pairs;
  a.skip_bad = true;
  a.allow_outside_meshes = o.allow_outside_meshes;
  a.geotopo = o.geotopo;
  const scheduler::MpiSession none;  // not launched by mpirun: plain process
  const auto s = run_allpairs(a, none, true).run;
  return {fmt::format("1 process × {} thread(s){}", threads, reuse_prepared_shapes ? "" : ", per pair"),
          s.wall_seconds > 0 ? static_cast<double>(s.tasks_done) / s.wall_seconds : 0,
          s.wall_seconds,
          s.store_seconds,
          s.tasks_done,
          s.peak_rss_mb};
}

Measure measure_mpi(const BenchOptions& o, const fs::path& out, int ranks) {
  std::string cmd =
      mpirun_prefix(ranks) + fmt::format(
                                 "{} --json --log-level off allpairs --collection {} --out {} --threads 1 --method {} "
                                 "--shard-size {} --skip-bad",
                                 quote(self_binary()), quote(o.collection), quote(out.string()), o.method, o.shard_size);
  if (o.limit_pairs > 0) cmd += fmt::format(" --limit-pairs {}", o.limit_pairs);
  if (o.allow_outside_meshes) cmd += " --allow-outside-meshes";
  for (const std::string& arg : geotopo_flag_arguments(o.geotopo)) cmd += " " + quote(arg);
  cmd += " 2>/dev/null";
  const nlohmann::json j = launch_json(cmd, kExitSomePairsFailed).summary;
  return {fmt::format("{} MPI rank(s) × 1 thread", ranks),
          j.at("pairs_per_second").get<double>(),
          j.at("wall_seconds").get<double>(),
          j.at("store_seconds").get<double>(),
          j.at("pairs_done").get<std::uint64_t>(),
          j.at("peak_rss_mb").get<std::vector<double>>()};
}

int run_bench(const BenchOptions& options, const GlobalOptions& global) {
  char pattern[] = "/tmp/topomorph-bench-XXXXXX";
  const fs::path work = options.work.empty() ? fs::path(::mkdtemp(pattern)) : fs::path(options.work);
  fs::create_directories(work);
  BenchOptions o = options;
  o.allow_outside_meshes = global.allow_outside_meshes;
  if (o.collection.empty()) {
    // The default benchmark collection: `topomorph generate` with its defaults (75 shapes).
    o.collection = (work / "collection").string();
    const std::string cmd = quote(self_binary()) + " --log-level warn generate --out " + quote(o.collection) + " >/dev/null";
    if (std::system(cmd.c_str()) != 0) throw Error("bench: `topomorph generate` failed: " + cmd);
  }
  std::vector<Measure> m;
  spdlog::info("bench allpairs: {} (method {}), scratch stores in {}", o.collection, o.method, work.string());
  m.push_back(measure_local(o, work / "t1", 1));
  m.push_back(measure_local(o, work / "t2", 2));
  if (!o.skip_mpi) {
    m.push_back(measure_mpi(o, work / "r1", 1));
    m.push_back(measure_mpi(o, work / "r2", 2));
  }
  // Before prepared shapes were shared: both shapes prepared again for every pair (1 thread).
  if (!o.skip_reuse_study) m.push_back(measure_local(o, work / "p1", 1, false));
  const double thread_speedup = m[1].pairs_per_second / std::max(m[0].pairs_per_second, 1e-12);
  const double rank_speedup = o.skip_mpi ? 0.0 : m[3].pairs_per_second / std::max(m[2].pairs_per_second, 1e-12);
  const double reuse_speedup = o.skip_reuse_study ? 0.0 : m[0].pairs_per_second / std::max(m.back().pairs_per_second, 1e-12);
  // Store overhead: rank 0's main-thread time committing batches and consolidating, against the
  // run's wall time (compute happens on the oneTBB threads meanwhile).
  const double store_share = m[1].store_seconds / std::max(m[1].wall_seconds - m[1].store_seconds, 1e-12);
  if (global.json) {
    nlohmann::json j{{"collection", o.collection},
                     {"method", o.method},
                     {"thread_speedup", thread_speedup},
                     {"rank_speedup", rank_speedup},
                     {"store_share_of_compute", store_share},
                     {"prepared_shape_speedup", reuse_speedup},
                     {"runs", nlohmann::json::array()}};
    for (const auto& r : m)
      j["runs"].push_back({{"run", r.label},
                           {"pairs", r.pairs},
                           {"pairs_per_second", r.pairs_per_second},
                           {"wall_seconds", r.wall_seconds},
                           {"store_seconds", r.store_seconds},
                           {"peak_rss_mb", r.peak_rss_mb}});
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format("{:<28} {:>7} {:>10} {:>9} {:>9}  {}\n", "run", "pairs", "pairs/s", "wall s", "store s",
                             "peak MiB per rank");
    for (const auto& r : m) {
      std::string rss;
      for (double mb : r.peak_rss_mb) rss += fmt::format("{}{:.0f}", rss.empty() ? "" : " ", mb);
      std::cout << fmt::format("{:<28} {:>7} {:>10.2f} {:>9.3f} {:>9.4f}  {}\n", r.label, r.pairs, r.pairs_per_second,
                               r.wall_seconds, r.store_seconds, rss);
    }
    std::cout << fmt::format("speed-up 2 vs 1 threads: {:.2f}x (goal >= 1.8x)\n", thread_speedup);
    if (!o.skip_mpi) std::cout << fmt::format("speed-up 2 vs 1 MPI ranks: {:.2f}x (goal >= 1.8x)\n", rank_speedup);
    std::cout << fmt::format("store overhead: {:.2f}% of compute (goal <= 5%)\n", 100.0 * store_share);
    if (!o.skip_reuse_study)
      std::cout << fmt::format("shapes prepared once per rank vs per pair (1 thread): {:.2f}x pairs/s\n", reuse_speedup);
  }
  if (options.work.empty()) fs::remove_all(work);
  return 0;
}

}  // namespace

void add_bench_allpairs_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd =
      bench.add_subcommand("allpairs", "All-pairs throughput: 1 vs 2 threads, 1 vs 2 MPI ranks, store overhead, peak memory");
  cmd->add_option("--collection", o->collection,
                  "Shape collection folder (default: `topomorph generate`'s default collection, written to the scratch folder)");
  cmd->add_option("--method", o->method, "Matcher")->check(CLI::IsMember({"geotopo", "baseline"}));
  cmd->add_option("--limit-pairs", o->limit_pairs, "Only the first N pairs (0 = all)");
  cmd->add_option("--shard-size", o->shard_size, "Pairs per shard")->check(count_in(1));
  cmd->add_option("--work", o->work, "Keep the scratch stores in this folder (default: a removed temporary folder)");
  cmd->add_flag("--no-mpi", o->skip_mpi, "Skip the mpirun runs");
  cmd->add_flag("--no-reuse-study", o->skip_reuse_study,
                "Skip the 1-thread run that prepares both shapes for every pair (the before of shared prepared shapes)");
  add_geotopo_flags(cmd, o->geotopo);
  cmd->footer(examples({"topomorph bench allpairs", "topomorph bench allpairs --collection bench-collection/ --method baseline",
                        "topomorph --json bench allpairs --collection bench-collection/ --limit-pairs 500"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return run_bench(*o, global); }; });
}

}  // namespace topomorph::engine
