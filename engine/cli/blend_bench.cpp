// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blending benchmark.
#include "engine/cli/blend_bench.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <map>
#include <mutex>
#include <vector>

#include "core/blend/sample_blend_paths.h"
#include "core/common/errors.h"
#include "core/geotopo/correspond.h"
#include "core/synthetic/collection.h"
#include "scheduler/local_executor.h"

namespace topomorph::engine {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
// CPU seconds of the calling thread / of the whole process: on a shared machine, paths per CPU second
// is the per-core rate other jobs do not dilute (wall-clock rates are printed beside it).
double cpu_seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double pct(std::size_t a, std::size_t b) { return b ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 0.0; }

std::string row(const std::string& name, const BlendQualityTally& t) {
  return fmt::format(
      "{:<11} {:5} {:6} {:7} | {:6.2f} {:6.2f} {:6.2f} {:5} | {:6.2f} {:6.2f} {:6.2f} {:6.2f} | {:6.2f} {:6.2f} {:6.2f} "
      "{:6.2f} {:5.1f} | {:5} {:5}\n",
      name, t.pairs, t.paths, t.inbetweens, pct(t.blown, t.inbetweens), pct(t.nonfinite, t.inbetweens),
      pct(t.detached, t.inbetweens), t.invalid, pct(t.rejected_global, t.inbetweens), pct(t.rejected_group, t.inbetweens),
      pct(t.rejected_contact, t.inbetweens), pct(t.rejected_any, t.inbetweens), pct(t.paths_blown, t.paths),
      pct(t.paths_detached, t.paths), pct(t.paths_rejected, t.paths), pct(t.paths_all_rejected, t.paths),
      t.paths ? static_cast<double>(t.kept) / static_cast<double>(t.paths) : 0.0, t.blown_kept, t.detached_kept);
}

nlohmann::json tally_json(const BlendQualityTally& t) {
  return {{"pairs", t.pairs},
          {"paths", t.paths},
          {"inbetweens", t.inbetweens},
          {"blown_up", t.blown},
          {"non_finite", t.nonfinite},
          {"detached", t.detached},
          {"invalid", t.invalid},
          {"rejected_global", t.rejected_global},
          {"rejected_group", t.rejected_group},
          {"rejected_contact", t.rejected_contact},
          {"rejected_any", t.rejected_any},
          {"paths_blown_up", t.paths_blown},
          {"paths_detached", t.paths_detached},
          {"paths_rejected", t.paths_rejected},
          {"paths_all_rejected", t.paths_all_rejected},
          {"kept", t.kept},
          {"blown_up_kept", t.blown_kept},
          {"detached_kept", t.detached_kept}};
}

struct BenchPair {
  std::size_t source = 0, target = 0;
  Correspondence correspondence;
};

}  // namespace

std::string run_blend_bench(const BlendBenchOptions& o, nlohmann::json& json) {
  CollectionSpec spec;
  spec.count = o.count;
  spec.seed = o.seed;
  spec.shape.exact = o.exact;
  if (!o.category.empty()) {
    const auto c = parse_category(o.category);
    if (!c) throw InvalidInput("unknown category '" + o.category + "'");
    spec.categories = {*c};
  }
  const std::vector<CollectionShape> shapes = generate_collection(spec);
  const scheduler::LocalExecutor two(2);
  std::string out;

  // GeoTopo within each category (two threads), then each shape's nearest partners.
  const auto t_corr = Clock::now();
  std::vector<PreparedShape> prepared;
  for (const CollectionShape& s : shapes) prepared.emplace_back(s.shape.graph);
  std::vector<std::pair<std::size_t, std::size_t>> ordered;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j)
      if (i != j && shapes[i].category == shapes[j].category) ordered.emplace_back(i, j);
  std::vector<GeoTopoResult> results(ordered.size());
  two.for_each_index(ordered.size(),
                     [&](std::size_t k) { results[k] = correspond(prepared[ordered[k].first], prepared[ordered[k].second]); });
  std::vector<BenchPair> pairs;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    std::vector<std::pair<double, std::size_t>> by_energy;
    for (std::size_t k = 0; k < ordered.size(); ++k)
      if (ordered[k].first == i) by_energy.emplace_back(results[k].energy, k);
    std::sort(by_energy.begin(), by_energy.end());
    for (std::size_t r = 0; r < std::min(o.nearest, by_energy.size()); ++r)
      pairs.push_back({i, ordered[by_energy[r].second].second, results[by_energy[r].second].correspondence});
  }
  out += fmt::format(
      "benchmark: {} shapes per category, seed {}, {} GeoTopo pairs in {:.1f} s; {} blend pairs (each shape "
      "with its {} nearest)\n",
      spec.count, spec.seed, ordered.size(), seconds_since(t_corr), pairs.size(), o.nearest);
  out += fmt::format(
      "blend: {} paths x {} in-betweens per pair; detached = more components than either input at {:.3f} l; "
      "blown up = box diagonal over {:.2f}x the larger input's\n",
      o.paths, o.inbetweens, o.quality.touch, o.quality.blown_factor);
  json["benchmark"] = {{"shapes_per_category", spec.count},
                       {"seed", spec.seed},
                       {"pairs", pairs.size()},
                       {"nearest", o.nearest},
                       {"paths", o.paths},
                       {"inbetweens", o.inbetweens},
                       {"touch", o.quality.touch},
                       {"blown_factor", o.quality.blown_factor}};

  BlendOptions options;
  options.paths = o.paths;
  options.inbetweens = o.inbetweens;
  options.distinct = 0;
  if (o.measure_quality) {
    BlendOptions all = options;
    all.keep_rejected = true;
    std::vector<BlendQualityTally> pair_tally(pairs.size());
    std::vector<std::vector<BlendQualityTally>> path_tally(pairs.size(), std::vector<BlendQualityTally>(o.paths));
    std::vector<std::string> failures(pairs.size());
    const auto t_q = Clock::now();
    two.for_each_index(pairs.size(), [&](std::size_t k) {
      const BenchPair& pr = pairs[k];
      try {
        const auto plan = prepare_blend(shapes[pr.source].shape.graph, shapes[pr.target].shape.graph, pr.correspondence);
        const BlendQualityMeter meter(*plan, o.quality);
        pair_tally[k].pairs = 1;
        for (std::size_t p = 0; p < o.paths; ++p) {
          path_tally[k][p] = meter.measure(blend_path(*plan, p, path_seed(spec.seed ^ (k * 7919), p), all));
          pair_tally[k].add(path_tally[k][p]);
        }
      } catch (const std::exception& e) {
        failures[k] = shapes[pr.source].name + " -> " + shapes[pr.target].name + ": " + e.what();
      }
    });
    std::map<std::string, BlendQualityTally> per_category;
    std::vector<BlendQualityTally> per_path(o.paths);
    std::vector<std::pair<double, std::string>> worst;
    std::size_t failed = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      failed += failures[k].empty() ? 0 : 1;
      per_category[to_string(shapes[pairs[k].source].category)].add(pair_tally[k]);
      for (std::size_t p = 0; p < o.paths; ++p) {
        const BlendQualityTally& t = path_tally[k][p];
        per_path[p].add(t);
        if (o.worst > 0)
          worst.emplace_back(static_cast<double>(t.detached + t.rejected_any) + 0.001 * static_cast<double>(p),
                             fmt::format("{} -> {} path {}: detached {}, rejected {} (global {}, group {}, contact {}) of {}",
                                         shapes[pairs[k].source].name, shapes[pairs[k].target].name, p, t.detached,
                                         t.rejected_any, t.rejected_global, t.rejected_group, t.rejected_contact, t.inbetweens));
      }
    }
    out += fmt::format(
        "\nplausibility (% of in-betweens; p.* columns: % of paths with any such in-between; kept: mean kept per path; k.blw / "
        "k.det: blown-up / detached in-betweens the filters keep, counts), "
        "{:.1f} s, {} failed pairs\n",
        seconds_since(t_q), failed);
    out += fmt::format(
        "{:<11} {:>5} {:>6} {:>7} | {:>6} {:>6} {:>6} {:>5} | {:>6} {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} {:>6} {:>5} | {:>5} "
        "{:>5}\n",
        "category", "pairs", "paths", "inbetw", "blown", "nonfin", "detach", "inval", "r.glob", "r.grp", "r.cont", "r.any",
        "p.blow", "p.det", "p.rej", "p.all", "kept", "k.blw", "k.det");
    BlendQualityTally pooled;
    nlohmann::json categories = nlohmann::json::object();
    for (const Category c : spec.categories) {
      const auto it = per_category.find(to_string(c));
      if (it == per_category.end()) continue;
      out += row(it->first, it->second);
      categories[it->first] = tally_json(it->second);
      pooled.add(it->second);
    }
    out += row("pooled", pooled);
    out += "per path index (pooled over pairs):\n";
    nlohmann::json by_path = nlohmann::json::array();
    for (std::size_t p = 0; p < o.paths; ++p) {
      out += row(fmt::format("path {}", p), per_path[p]);
      by_path.push_back(tally_json(per_path[p]));
    }
    for (const std::string& f : failures)
      if (!f.empty()) out += "failed: " + f + "\n";
    if (o.worst > 0) {
      std::sort(worst.rbegin(), worst.rend());
      out += "worst paths:\n";
      for (std::size_t i = 0; i < std::min(o.worst, worst.size()); ++i) out += "  " + worst[i].second + "\n";
    }
    json["plausibility"] = {{"categories", categories},
                            {"pooled", tally_json(pooled)},
                            {"per_path", by_path},
                            {"failed_pairs", failed},
                            {"seconds", seconds_since(t_q)}};
  }

  if (o.measure_speed) {
    // Filtered paths (the normal mode: rejected in-betweens dropped, kept ones described) on pairs whose
    // two shapes have 12-24 parts each.
    std::vector<std::size_t> mid;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const std::size_t a = shapes[pairs[k].source].shape.graph.part_count(),
                        b = shapes[pairs[k].target].shape.graph.part_count();
      if (a >= 12 && a <= 24 && b >= 12 && b <= 24) mid.push_back(k);
    }
    std::vector<std::shared_ptr<const BlendPlan>> plans(mid.size());
    std::vector<double> plan_ms, path_ms;
    for (std::size_t m = 0; m < mid.size(); ++m) {
      const BenchPair& pr = pairs[mid[m]];
      const auto t0 = Clock::now();
      plans[m] = prepare_blend(shapes[pr.source].shape.graph, shapes[pr.target].shape.graph, pr.correspondence);
      plan_ms.push_back(1e3 * seconds_since(t0));
    }
    BlendOptions filtered = options;
    filtered.describe = true;
    std::size_t nodes = 0;
    const auto t_serial = Clock::now();
    const double cpu_serial = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
    for (std::size_t m = 0; m < mid.size(); ++m) {
      nodes += plans[m]->graph().nodes.size();
      for (std::size_t p = 0; p < o.paths; ++p) {
        const auto t0 = Clock::now();
        (void)blend_path(*plans[m], p, path_seed(spec.seed, p), filtered);
        path_ms.push_back(1e3 * seconds_since(t0));
      }
    }
    const double serial = seconds_since(t_serial);
    const double serial_cpu = cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - cpu_serial;
    std::sort(path_ms.begin(), path_ms.end());
    std::sort(plan_ms.begin(), plan_ms.end());
    const std::size_t units = mid.size() * o.paths;
    out +=
        fmt::format("\nspeed: {} pairs of 12-24 parts (mean {:.1f} augmented nodes), {} filtered paths of b* = {}\n", mid.size(),
                    mid.empty() ? 0.0 : static_cast<double>(nodes) / static_cast<double>(mid.size()), units, o.inbetweens);
    nlohmann::json speed = {{"pairs", mid.size()}, {"paths", units}, {"inbetweens", o.inbetweens}};
    if (!path_ms.empty()) {
      out += fmt::format("  plan: median {:.2f} ms, max {:.2f} ms per pair\n", plan_ms[plan_ms.size() / 2], plan_ms.back());
      out +=
          fmt::format("  path: median {:.2f} ms, p90 {:.2f} ms, max {:.2f} ms; serial: {:.1f} paths/s ({:.1f} per CPU second)\n",
                      path_ms[path_ms.size() / 2], path_ms[path_ms.size() * 9 / 10], path_ms.back(),
                      static_cast<double>(units) / serial, static_cast<double>(units) / serial_cpu);
      speed["serial_paths_per_cpu_second"] = static_cast<double>(units) / serial_cpu;
      speed["plan_ms_median"] = plan_ms[plan_ms.size() / 2];
      speed["path_ms_median"] = path_ms[path_ms.size() / 2];
      speed["path_ms_p90"] = path_ms[path_ms.size() * 9 / 10];
      speed["serial_paths_per_second"] = static_cast<double>(units) / serial;
      for (std::size_t threads : {1u, 2u}) {
        const scheduler::LocalExecutor executor(threads);
        const auto t0 = Clock::now();
        const double c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
        executor.for_each_index(units, [&](std::size_t u) {
          const std::size_t m = u / o.paths, p = u % o.paths;
          (void)blend_path(*plans[m], p, path_seed(spec.seed, p), filtered);
        });
        const double s = seconds_since(t0);
        const double cpu = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
        const double rate = static_cast<double>(units) / s;
        out += fmt::format("  {} thread{}: {:.1f} paths/s ({:.1f} per thread; {:.1f} per CPU second)\n", threads,
                           threads > 1 ? "s" : "", rate, rate / static_cast<double>(threads), static_cast<double>(units) / cpu);
        speed[fmt::format("paths_per_second_{}_threads", threads)] = rate;
        speed[fmt::format("paths_per_cpu_second_{}_threads", threads)] = static_cast<double>(units) / cpu;
      }
    }
    json["speed"] = speed;
  }
  return out;
}

}  // namespace topomorph::engine
