// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph bench blends` — blends at scale (issue 11): filtered paths/s at 1 vs 2
// threads and 1 vs 2 MPI ranks on one all-pairs store, the store's share of the wall time, peak
// memory per rank and bytes stored per kept in-between. Each configuration is a real
// `topomorph blends` process (the MPI ones under mpirun) into its own run RESULTS/blends/bench-*.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "engine/cli/bench_launch.h"
#include "engine/cli/command.h"
#include "storage/result_schema.h"

namespace topomorph::engine {
namespace fs = std::filesystem;
namespace {

struct BenchBlendsOptions {
  std::string results;  ///< an all-pairs store; default: generated and computed in the scratch folder
  std::string pairs = "nearest:2";
  std::size_t paths = 20, inbetweens = 20;
  std::string work;
  bool skip_mpi = false;
};

/// One `blends` process. Columns (README "Blends at scale"):
///   run s      dispatch start to the last batch durable (what paths/s divides by)
///   commit s   wall time of rank 0's writer thread in the commit sink (overlaps compute), and its
///   commit cpu CPU time (getrusage RUSAGE_THREAD)
///   wait s     after the last path: waiting for the batches still being written
///   consol s   consolidation into blends.h5 after the run (wall; consol cpu: its CPU time)
///   process s  the whole `blends` process as the bench saw it (reading the store, preparing the
///              pairs, the run, consolidation, exit); cpu s: CPU of it and its children (all ranks)
///   run cpu    CPU seconds of the run phase, all ranks (compute, dispatch, MPI, commits): what a
///              loaded machine still measures fairly
///   idle s     per rank, seconds its compute threads waited for work during the run
struct Measure {
  std::string label;
  double paths_per_second = 0, wall_seconds = 0, store_seconds = 0, store_cpu_seconds = 0, store_wait_seconds = 0,
         consolidate_seconds = 0, consolidate_cpu_seconds = 0, process_seconds = 0, cpu_seconds = 0;
  std::uint64_t paths = 0, kept = 0, bytes = 0;
  std::vector<double> peak_rss_mb, run_cpu_seconds, run_idle_seconds;
};

const auto quote = shell_quote;

/// Runs `blends` (under mpirun with `ranks` > 0) into run `run` and reads its JSON summary.
Measure measure(const BenchBlendsOptions& o, const std::string& results, const std::string& run, std::size_t threads, int ranks) {
  const fs::path dir = fs::path(results) / storage::schema::kBlendRunsDir / run;
  fs::remove_all(dir);
  const std::string cmd =
      mpirun_prefix(ranks) + fmt::format(
                                 "{} --json --log-level off blends {} --pairs {} --paths {} --inbetweens {} --threads {} "
                                 "--run {} 2>/dev/null",
                                 quote(self_binary()), quote(results), quote(o.pairs), o.paths, o.inbetweens, threads, run);
  const LaunchResult launched = launch_json(cmd, 2);  // 2: some paths failed (still measured)
  const nlohmann::json& j = launched.summary;
  Measure m;
  m.process_seconds = launched.wall_seconds;
  m.cpu_seconds = launched.cpu_seconds;
  m.store_cpu_seconds = j.at("store_cpu_seconds").get<double>();
  m.store_wait_seconds = j.at("store_wait_seconds").get<double>();
  m.consolidate_cpu_seconds = j.at("consolidate_cpu_seconds").get<double>();
  m.label =
      ranks > 0 ? fmt::format("{} MPI rank(s) x {} thread", ranks, threads) : fmt::format("1 process x {} thread(s)", threads);
  m.paths_per_second = j.at("paths_per_second").get<double>();
  m.wall_seconds = j.at("wall_seconds").get<double>();
  m.store_seconds = j.at("store_seconds").get<double>();
  m.consolidate_seconds = j.at("consolidate_seconds").get<double>();
  m.paths = j.at("paths_done").get<std::uint64_t>();
  m.kept = j.at("inbetweens_kept").get<std::uint64_t>();
  m.bytes = j.at("blends_bytes").get<std::uint64_t>();
  m.peak_rss_mb = j.at("peak_rss_mb").get<std::vector<double>>();
  m.run_cpu_seconds = j.at("run_cpu_seconds").get<std::vector<double>>();
  m.run_idle_seconds = j.at("run_idle_seconds").get<std::vector<double>>();
  fs::remove_all(dir);
  return m;
}

int run_bench(const BenchBlendsOptions& options, const GlobalOptions& global) {
  char pattern[] = "/tmp/topomorph-bench-blends-XXXXXX";
  const fs::path work = options.work.empty() ? fs::path(::mkdtemp(pattern)) : fs::path(options.work);
  fs::create_directories(work);
  BenchBlendsOptions o = options;
  if (o.results.empty()) {
    // The default benchmark collection (`topomorph generate`, 75 shapes) and its all-pairs store
    // (method baseline: the bench measures blending, not matching).
    const fs::path collection = work / "collection";
    o.results = (work / "store").string();
    const std::string gen =
        quote(self_binary()) + " --log-level warn generate --out " + quote(collection.string()) + " >/dev/null";
    if (std::system(gen.c_str()) != 0) throw Error("bench: `topomorph generate` failed: " + gen);
    const std::string all = quote(self_binary()) + " --log-level warn allpairs --collection " + quote(collection.string()) +
                            " --out " + quote(o.results) + " --method baseline >/dev/null";
    if (std::system(all.c_str()) != 0) throw Error("bench: `topomorph allpairs` failed: " + all);
  }
  spdlog::info("bench blends: {} --pairs {} --paths {} --inbetweens {}", o.results, o.pairs, o.paths, o.inbetweens);
  std::vector<Measure> m;
  m.push_back(measure(o, o.results, "bench-t1", 1, 0));
  m.push_back(measure(o, o.results, "bench-t2", 2, 0));
  if (!o.skip_mpi) {
    m.push_back(measure(o, o.results, "bench-r1", 1, 1));
    m.push_back(measure(o, o.results, "bench-r2", 1, 2));
  }
  const double thread_speedup = m[1].paths_per_second / std::max(m[0].paths_per_second, 1e-12);
  const double rank_speedup = o.skip_mpi ? 0.0 : m[3].paths_per_second / std::max(m[2].paths_per_second, 1e-12);
  // The store's share of the wall time: what the run waited for the store (the batches still being
  // written after the last path, then consolidation) against the run plus consolidation. Commits
  // during the run overlap compute on the writer thread; their CPU share is reported beside it.
  const Measure& t2 = m[1];
  const double store_share =
      (t2.store_wait_seconds + t2.consolidate_seconds) / std::max(t2.wall_seconds + t2.consolidate_seconds, 1e-12);
  const double store_cpu_share = (t2.store_cpu_seconds + t2.consolidate_cpu_seconds) / std::max(t2.cpu_seconds, 1e-12);
  const double end_to_end_thread_speedup = (m[0].process_seconds) / std::max(m[1].process_seconds, 1e-12);
  const double end_to_end_rank_speedup = o.skip_mpi ? 0.0 : m[2].process_seconds / std::max(m[3].process_seconds, 1e-12);
  const double bytes_per_inbetween = static_cast<double>(t2.bytes) / std::max<double>(static_cast<double>(t2.kept), 1.0);
  if (global.json) {
    nlohmann::json j{{"results", o.results},
                     {"pairs", o.pairs},
                     {"paths_per_pair", o.paths},
                     {"inbetweens", o.inbetweens},
                     {"thread_speedup", thread_speedup},
                     {"rank_speedup", rank_speedup},
                     {"store_share_of_wall", store_share},
                     {"store_share_of_cpu", store_cpu_share},
                     {"process_thread_speedup", end_to_end_thread_speedup},
                     {"process_rank_speedup", end_to_end_rank_speedup},
                     {"bytes_per_kept_inbetween", bytes_per_inbetween},
                     {"runs", nlohmann::json::array()}};
    for (const auto& r : m)
      j["runs"].push_back({{"run", r.label},
                           {"paths", r.paths},
                           {"paths_per_second", r.paths_per_second},
                           {"wall_seconds", r.wall_seconds},
                           {"store_seconds", r.store_seconds},
                           {"store_cpu_seconds", r.store_cpu_seconds},
                           {"store_wait_seconds", r.store_wait_seconds},
                           {"consolidate_seconds", r.consolidate_seconds},
                           {"consolidate_cpu_seconds", r.consolidate_cpu_seconds},
                           {"process_seconds", r.process_seconds},
                           {"cpu_seconds", r.cpu_seconds},
                           {"inbetweens_kept", r.kept},
                           {"blends_bytes", r.bytes},
                           {"peak_rss_mb", r.peak_rss_mb},
                           {"run_cpu_seconds", r.run_cpu_seconds},
                           {"run_idle_seconds", r.run_idle_seconds}});
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format("{:<26} {:>6} {:>8} {:>7} {:>7} {:>8} {:>10} {:>6} {:>8} {:>10} {:>9} {:>7} {:>6}  {:<17}  {}\n",
                             "run", "paths", "paths/s", "run s", "run cpu", "commit s", "commit cpu", "wait s", "consol s",
                             "consol cpu", "process s", "cpu s", "kept", "peak MiB per rank", "idle s per rank");
    for (const auto& r : m) {
      std::string rss;
      for (double mb : r.peak_rss_mb) rss += fmt::format("{}{:.0f}", rss.empty() ? "" : " ", mb);
      std::string idle;
      double run_cpu = 0;
      for (double s : r.run_idle_seconds) idle += fmt::format("{}{:.2f}", idle.empty() ? "" : " ", s);
      for (double s : r.run_cpu_seconds) run_cpu += s;
      std::cout << fmt::format(
          "{:<26} {:>6} {:>8.2f} {:>7.2f} {:>7.2f} {:>8.2f} {:>10.2f} {:>6.2f} {:>8.2f} {:>10.2f} {:>9.2f} {:>7.2f} {:>6}  "
          "{:<17}  {}\n",
          r.label, r.paths, r.paths_per_second, r.wall_seconds, run_cpu, r.store_seconds, r.store_cpu_seconds,
          r.store_wait_seconds, r.consolidate_seconds, r.consolidate_cpu_seconds, r.process_seconds, r.cpu_seconds, r.kept, rss,
          idle);
    }
    std::cout << fmt::format("speed-up 2 vs 1 threads: {:.2f}x paths/s (goal >= 1.8x), {:.2f}x process wall\n", thread_speedup,
                             end_to_end_thread_speedup);
    if (!o.skip_mpi)
      std::cout << fmt::format("speed-up 2 vs 1 MPI ranks: {:.2f}x paths/s (goal >= 1.8x), {:.2f}x process wall\n", rank_speedup,
                               end_to_end_rank_speedup);
    std::cout << fmt::format(
        "store share (2 threads): {:.2f}% of run + consolidation wall waited for the store (end wait + consolidation); "
        "{:.2f}% of the process CPU (commits + consolidation)\n",
        100.0 * store_share, 100.0 * store_cpu_share);
    std::cout << fmt::format("bytes stored per kept in-between (blends.h5): {:.0f}\n", bytes_per_inbetween);
    const double rate = std::max(m[0].paths_per_second, t2.paths_per_second);
    std::cout << fmt::format(
        "8 h at the best rate here ({:.1f} paths/s on this node): {:.0f} paths; 16 such nodes: {:.0f} paths\n", rate,
        rate * 8 * 3600, rate * 8 * 3600 * 16);
  }
  if (options.work.empty()) fs::remove_all(work);
  return 0;
}

}  // namespace

void add_bench_blends_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<BenchBlendsOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "blends", "Blends at scale: filtered paths/s 1 vs 2 threads and ranks, store share, peak memory, bytes per in-between");
  cmd->add_option("--results", o->results,
                  "All-pairs store to blend (default: the default generated collection and its baseline store, in the scratch "
                  "folder)");
  cmd->add_option("--pairs", o->pairs, "Pairs of the runs (as `blends --pairs`)")->capture_default_str();
  cmd->add_option("--paths", o->paths, "Paths per pair")->check(count_in(1))->capture_default_str();
  cmd->add_option("--inbetweens", o->inbetweens, "In-betweens per path")->check(count_in(1))->capture_default_str();
  cmd->add_option("--work", o->work, "Keep the scratch folder here (default: a removed temporary folder)");
  cmd->add_flag("--no-mpi", o->skip_mpi, "Skip the mpirun runs");
  cmd->footer(
      examples({"topomorph bench blends", "topomorph bench blends --results chairs.results --pairs nearest:1 --paths 50"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return run_bench(*o, global); }; });
}

}  // namespace topomorph::engine
