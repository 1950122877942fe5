// SPDX-License-Identifier: GPL-3.0-or-later
// Blending quality and speed on the procedural benchmark (issue 10 "Plausibility" and "Speed"): for
// each shape, its GeoTopo-nearest shapes of its category; every path of every such pair is sampled
// with its rejected in-betweens kept, and each in-between is classed as blown up (box diagonal over
// 1.5× the larger input's), non-finite, detached (more connected components than either input, parts
// touching when their abstractions come within --touch × ℓ, default 0.02ℓ) and rejected by each
// filter; per category, pooled, and per path. Then the speed of filtered paths (b* in-betweens with
// their filters, the in-betweens the filters keep emitted) on pairs of 12-24 parts, on 1 and 2
// threads (oneTBB here only; the core is thread-free).
// Usage: topomorph_blend_quality [shapes per category = 15] [seed = 2026] [--nearest K = 3]
//        [--paths N = 20] [--inbetweens B = 20] [--category NAME] [--touch X = 0.02] [--no-speed]
//        [--speed-only] [--worst N] [--exact]
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "core/blend/sample_blend_paths.h"
#include "core/geotopo/correspond.h"
#include "core/graph/validate.h"
#include "core/synthetic/collection.h"

namespace {

using namespace topomorph;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Connected components of a graph's parts, two parts touching when some samples of theirs are within
// `tolerance` (metres): the geometric connectivity, whatever the contact list says. Samples are at
// most `tolerance` apart along each parameter direction (5-64 per direction), so a touching pair is
// found within about 1.7 × tolerance at worst.
std::size_t touching_components(const StructureGraph& g, double tolerance) {
  const std::size_t n = g.part_count();
  std::vector<std::vector<Vec3>> samples(n);
  std::vector<Box3> boxes(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Part& p = g.parts[PartId(i)];
    const std::vector<Vec3>& c = p.controls();
    double span = 0.0;  // control-polygon length along the longer direction: an upper bound of the extent
    if (p.is_curve()) {
      for (std::size_t k = 1; k < c.size(); ++k) span += (c[k] - c[k - 1]).norm();
    } else {
      const BSplineSheet& s = p.sheet();
      double su = 0.0, sv = 0.0;
      for (std::size_t a = 1; a < s.count_u(); ++a)
        su = std::max(su, (s.control(a, 0) - s.control(a - 1, 0)).norm() * static_cast<double>(s.count_u() - 1));
      for (std::size_t b = 1; b < s.count_v(); ++b)
        sv = std::max(sv, (s.control(0, b) - s.control(0, b - 1)).norm() * static_cast<double>(s.count_v() - 1));
      span = std::max(su, sv);
    }
    const auto e = static_cast<std::size_t>(std::clamp(std::ceil(span / std::max(tolerance, 1e-12)) + 1.0, 5.0, 64.0));
    samples[i] = p.sample(e);
    for (const Vec3& x : samples[i]) boxes[i].extend(x);
  }
  std::vector<std::size_t> root(n);
  for (std::size_t i = 0; i < n; ++i) root[i] = i;
  const auto find = [&](std::size_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  const double t2 = tolerance * tolerance;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (find(i) == find(j)) continue;
      if (boxes[i].exteriorDistance(boxes[j]) > tolerance) continue;
      bool touch = false;
      for (const Vec3& a : samples[i]) {
        for (const Vec3& b : samples[j])
          if ((a - b).squaredNorm() <= t2) {
            touch = true;
            break;
          }
        if (touch) break;
      }
      if (touch) root[find(j)] = find(i);
    }
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) count += find(i) == i ? 1 : 0;
  return count;
}

bool finite_graph(const StructureGraph& g) {
  for (const Part& p : g.parts)
    for (const Vec3& c : p.controls())
      if (!c.allFinite()) return false;
  return true;
}

struct Tally {
  std::size_t pairs = 0, paths = 0, inbetweens = 0;
  std::size_t blown = 0, nonfinite = 0, detached = 0, invalid = 0;
  std::size_t rej_global = 0, rej_group = 0, rej_contact = 0, rej_any = 0;
  std::size_t paths_blown = 0, paths_detached = 0, paths_rejected = 0, paths_all_rejected = 0;
  std::size_t path_kept_total = 0;
  void add(const Tally& o) {
    pairs += o.pairs;
    paths += o.paths;
    inbetweens += o.inbetweens;
    blown += o.blown;
    nonfinite += o.nonfinite;
    detached += o.detached;
    invalid += o.invalid;
    rej_global += o.rej_global;
    rej_group += o.rej_group;
    rej_contact += o.rej_contact;
    rej_any += o.rej_any;
    paths_blown += o.paths_blown;
    paths_detached += o.paths_detached;
    paths_rejected += o.paths_rejected;
    paths_all_rejected += o.paths_all_rejected;
    path_kept_total += o.path_kept_total;
  }
};

double pct(std::size_t a, std::size_t b) { return b ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 0.0; }

void print_row(const std::string& name, const Tally& t) {
  std::printf("%-11s %5zu %6zu %7zu | %6.2f %6.2f %6.2f %5zu | %6.2f %6.2f %6.2f %6.2f | %6.2f %6.2f %6.2f %6.2f %5.1f\n",
              name.c_str(), t.pairs, t.paths, t.inbetweens, pct(t.blown, t.inbetweens), pct(t.nonfinite, t.inbetweens),
              pct(t.detached, t.inbetweens), t.invalid, pct(t.rej_global, t.inbetweens), pct(t.rej_group, t.inbetweens),
              pct(t.rej_contact, t.inbetweens), pct(t.rej_any, t.inbetweens), pct(t.paths_blown, t.paths),
              pct(t.paths_detached, t.paths), pct(t.paths_rejected, t.paths), pct(t.paths_all_rejected, t.paths),
              t.paths ? static_cast<double>(t.path_kept_total) / static_cast<double>(t.paths) : 0.0);
}

struct Pair {
  std::size_t source = 0, target = 0;
  Correspondence correspondence;
};

}  // namespace

int main(int argc, char** argv) {
  CollectionSpec spec;
  BlendOptions options;
  std::size_t nearest = 3;
  std::string only_category;
  double touch = 0.02;
  bool speed = true, quality = true;
  std::size_t worst = 0;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--nearest") == 0 && i + 1 < argc)
      nearest = static_cast<std::size_t>(std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--paths") == 0 && i + 1 < argc)
      options.paths = static_cast<std::size_t>(std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--inbetweens") == 0 && i + 1 < argc)
      options.inbetweens = static_cast<std::size_t>(std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--category") == 0 && i + 1 < argc)
      only_category = argv[++i];
    else if (std::strcmp(argv[i], "--touch") == 0 && i + 1 < argc)
      touch = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--worst") == 0 && i + 1 < argc)
      worst = static_cast<std::size_t>(std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--no-speed") == 0)
      speed = false;
    else if (std::strcmp(argv[i], "--speed-only") == 0)
      quality = false;
    else if (std::strcmp(argv[i], "--exact") == 0)
      spec.shape.exact = true;
    else
      positional.emplace_back(argv[i]);
  }
  if (!positional.empty()) spec.count = static_cast<std::size_t>(std::atoi(positional[0].c_str()));
  if (positional.size() > 1) spec.seed = static_cast<std::uint64_t>(std::atoll(positional[1].c_str()));
  if (!only_category.empty()) {
    const auto c = parse_category(only_category);
    if (!c) {
      std::fprintf(stderr, "unknown category '%s'\n", only_category.c_str());
      return 64;
    }
    spec.categories = {*c};
  }
  const std::vector<CollectionShape> shapes = generate_collection(spec);

  // GeoTopo all-pairs within each category (two threads), then each shape's nearest partners.
  const auto t_corr = Clock::now();
  std::vector<PreparedShape> prepared;
  for (const CollectionShape& s : shapes) prepared.emplace_back(s.shape.graph);
  std::vector<std::pair<std::size_t, std::size_t>> ordered;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j)
      if (i != j && shapes[i].category == shapes[j].category) ordered.emplace_back(i, j);
  std::vector<GeoTopoResult> results(ordered.size());
  {
    tbb::task_arena arena(2);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, ordered.size(),
                        [&](std::size_t k) { results[k] = correspond(prepared[ordered[k].first], prepared[ordered[k].second]); });
    });
  }
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    std::vector<std::pair<double, std::size_t>> by_energy;
    for (std::size_t k = 0; k < ordered.size(); ++k)
      if (ordered[k].first == i) by_energy.emplace_back(results[k].energy, k);
    std::sort(by_energy.begin(), by_energy.end());
    for (std::size_t r = 0; r < std::min(nearest, by_energy.size()); ++r) {
      const std::size_t k = by_energy[r].second;
      pairs.push_back({i, ordered[k].second, results[k].correspondence});
    }
  }
  std::printf(
      "benchmark: %zu shapes per category, seed %llu, %zu GeoTopo pairs in %.1f s; %zu blend pairs (each shape with its %zu "
      "nearest)\n",
      spec.count, static_cast<unsigned long long>(spec.seed), ordered.size(), seconds_since(t_corr), pairs.size(), nearest);
  std::printf("blend: %zu paths x %zu in-betweens per pair; detached = more components than either input at %.3f l\n",
              options.paths, options.inbetweens, touch);

  if (quality) {
    BlendOptions all = options;
    all.keep_rejected = true;
    all.distinct = 0;
    std::map<std::string, Tally> per_category;
    std::vector<Tally> per_path(options.paths);
    std::vector<std::pair<double, std::string>> worst_paths;
    std::vector<Tally> pair_tally(pairs.size());
    std::vector<std::vector<Tally>> pair_path_tally(pairs.size(), std::vector<Tally>(options.paths));
    std::vector<std::vector<std::pair<double, std::string>>> pair_worst(pairs.size());
    std::atomic<std::size_t> failures{0};
    const auto t_q = Clock::now();
    tbb::task_arena arena(2);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t k) {
        const Pair& pr = pairs[k];
        const StructureGraph& src = shapes[pr.source].shape.graph;
        const StructureGraph& tgt = shapes[pr.target].shape.graph;
        try {
          const auto plan = prepare_blend(src, tgt, pr.correspondence);
          const double ell = plan->scale();
          const std::size_t inputs =
              std::max(touching_components(plan->source(), touch * ell), touching_components(plan->target(), touch * ell));
          const double limit =
              1.5 * std::max(plan->source().bounding_box().diagonal().norm(), plan->target().bounding_box().diagonal().norm());
          Tally& tally = pair_tally[k];
          tally.pairs = 1;
          for (std::size_t p = 0; p < options.paths; ++p) {
            const BlendPath path = blend_path(*plan, p, path_seed(spec.seed ^ (k * 7919), p), all);
            Tally t;
            t.paths = 1;
            bool any_blown = false, any_detached = false, any_rejected = false;
            std::size_t rejected = 0;
            for (const InBetween& ib : path.inbetweens) {
              ++t.inbetweens;
              const bool finite = finite_graph(ib.graph);
              const bool blown = ib.graph.bounding_box().diagonal().norm() > limit;
              const bool detached = touching_components(ib.graph, touch * ell) > inputs;
              const bool valid = validate(ib.graph).empty();
              t.nonfinite += finite ? 0 : 1;
              t.blown += blown ? 1 : 0;
              t.detached += detached ? 1 : 0;
              t.invalid += valid ? 0 : 1;
              t.rej_global += ib.scores.global_rejected ? 1 : 0;
              t.rej_group += ib.scores.group_rejected ? 1 : 0;
              t.rej_contact += ib.scores.contact_rejected ? 1 : 0;
              t.rej_any += ib.scores.is_plausible() ? 0 : 1;
              rejected += ib.scores.is_plausible() ? 0 : 1;
              any_blown = any_blown || blown;
              any_detached = any_detached || detached;
              any_rejected = any_rejected || !ib.scores.is_plausible();
            }
            t.paths_blown = any_blown ? 1 : 0;
            t.paths_detached = any_detached ? 1 : 0;
            t.paths_rejected = any_rejected ? 1 : 0;
            t.paths_all_rejected = rejected == path.inbetweens.size() ? 1 : 0;
            t.path_kept_total = path.kept;
            tally.add(t);
            pair_path_tally[k][p] = t;
            if (worst > 0)
              pair_worst[k].emplace_back(static_cast<double>(t.detached + t.rej_any) + 0.001 * static_cast<double>(p),
                                         shapes[pr.source].name + " -> " + shapes[pr.target].name + " path " + std::to_string(p) +
                                             ": detached " + std::to_string(t.detached) + ", rejected " +
                                             std::to_string(t.rej_any) + " (global " + std::to_string(t.rej_global) + ", group " +
                                             std::to_string(t.rej_group) + ", contact " + std::to_string(t.rej_contact) +
                                             ") of " + std::to_string(t.inbetweens));
          }
        } catch (const std::exception& e) {
          ++failures;
          std::fprintf(stderr, "pair %s -> %s failed: %s\n", shapes[pr.source].name.c_str(), shapes[pr.target].name.c_str(),
                       e.what());
        }
      });
    });
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      per_category[to_string(shapes[pairs[k].source].category)].add(pair_tally[k]);
      for (std::size_t p = 0; p < options.paths; ++p) per_path[p].add(pair_path_tally[k][p]);
      for (auto& w : pair_worst[k]) worst_paths.push_back(std::move(w));
    }
    std::printf(
        "\nplausibility (%% of in-betweens; path columns: %% of paths with any such in-between), %.1f s, %zu failed pairs\n",
        seconds_since(t_q), failures.load());
    std::printf("%-11s %5s %6s %7s | %6s %6s %6s %5s | %6s %6s %6s %6s | %6s %6s %6s %6s %5s\n", "category", "pairs", "paths",
                "inbetw", "blown", "nonfin", "detach", "inval", "r.glob", "r.grp", "r.cont", "r.any", "p.blow", "p.det", "p.rej",
                "p.all", "kept");
    Tally pooled;
    for (const Category c : spec.categories) {
      const auto it = per_category.find(to_string(c));
      if (it == per_category.end()) continue;
      print_row(it->first, it->second);
      pooled.add(it->second);
    }
    print_row("pooled", pooled);
    std::printf("per path index (pooled over pairs):\n");
    for (std::size_t p = 0; p < options.paths; ++p) print_row("path " + std::to_string(p), per_path[p]);
    if (worst > 0) {
      std::sort(worst_paths.rbegin(), worst_paths.rend());
      std::printf("worst paths:\n");
      for (std::size_t i = 0; i < std::min(worst, worst_paths.size()); ++i) std::printf("  %s\n", worst_paths[i].second.c_str());
    }
  }

  if (speed) {
    // Filtered paths (the normal mode: rejected in-betweens dropped, kept ones emitted with their
    // descriptors) on pairs whose two shapes have 12-24 parts each.
    std::vector<std::size_t> mid;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const std::size_t a = shapes[pairs[k].source].shape.graph.part_count(),
                        b = shapes[pairs[k].target].shape.graph.part_count();
      if (a >= 12 && a <= 24 && b >= 12 && b <= 24) mid.push_back(k);
    }
    std::vector<std::shared_ptr<const BlendPlan>> plans(mid.size());
    std::vector<double> plan_ms;
    for (std::size_t m = 0; m < mid.size(); ++m) {
      const Pair& pr = pairs[mid[m]];
      const auto t0 = Clock::now();
      plans[m] = prepare_blend(shapes[pr.source].shape.graph, shapes[pr.target].shape.graph, pr.correspondence);
      plan_ms.push_back(1e3 * seconds_since(t0));
    }
    BlendOptions filtered = options;
    filtered.distinct = 0;
    std::vector<double> path_ms;
    std::size_t nodes = 0;
    const auto t_serial = Clock::now();
    for (std::size_t m = 0; m < mid.size(); ++m) {
      nodes += plans[m]->graph().nodes.size();
      for (std::size_t p = 0; p < options.paths; ++p) {
        const auto t0 = Clock::now();
        const BlendPath path = blend_path(*plans[m], p, path_seed(spec.seed, p), filtered);
        path_ms.push_back(1e3 * seconds_since(t0));
        if (path.sampled != options.inbetweens) std::fprintf(stderr, "unexpected sample count\n");
      }
    }
    const double serial = seconds_since(t_serial);
    std::sort(path_ms.begin(), path_ms.end());
    std::sort(plan_ms.begin(), plan_ms.end());
    const std::size_t units = mid.size() * options.paths;
    std::printf("\nspeed: %zu pairs of 12-24 parts (mean %.1f augmented nodes), %zu filtered paths of b* = %zu\n", mid.size(),
                mid.empty() ? 0.0 : static_cast<double>(nodes) / static_cast<double>(mid.size()), units, options.inbetweens);
    if (!path_ms.empty()) {
      std::printf("  plan: median %.2f ms, max %.2f ms per pair\n", plan_ms[plan_ms.size() / 2], plan_ms.back());
      std::printf("  path: median %.2f ms, p90 %.2f ms, max %.2f ms; 1 thread: %.1f paths/s\n", path_ms[path_ms.size() / 2],
                  path_ms[path_ms.size() * 9 / 10], path_ms.back(), static_cast<double>(units) / serial);
      for (int threads : {1, 2}) {
        tbb::task_arena arena(threads);
        const auto t0 = Clock::now();
        arena.execute([&] {
          tbb::parallel_for(std::size_t{0}, units, [&](std::size_t u) {
            const std::size_t m = u / options.paths, p = u % options.paths;
            (void)blend_path(*plans[m], p, path_seed(spec.seed, p), filtered);
          });
        });
        const double s = seconds_since(t0);
        std::printf("  %d thread%s: %.1f paths/s (%.1f per thread)\n", threads, threads > 1 ? "s" : "",
                    static_cast<double>(units) / s, static_cast<double>(units) / s / threads);
      }
    }
  }
  return 0;
}
