// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the scale study of the collection analyses.
#include "engine/cli/analysis_scale.h"

#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numeric>
#include <utility>

#include "core/collection/bridge_paths.h"
#include "core/collection/bridges_from.h"
#include "core/collection/exploration_map.h"
#include "core/collection/k_medoids.h"
#include "core/collection/medoids.h"
#include "core/collection/part_graph.h"
#include "core/collection/shape_clusters.h"
#include "core/common/errors.h"
#include "core/common/pair_index.h"
#include "core/common/rng.h"
#include "core/synthetic/collection.h"
#include "core/synthetic/scale_workload.h"
#include "engine/cli/analysis_run.h"
#include "storage/allpairs_store.h"
#include "storage/durable_file.h"
#include "storage/native_graph.h"
#include "storage/result_schema.h"

namespace topomorph::engine {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::uint64_t digest(const std::vector<double>& values) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (double v : values) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    h = mix64(h ^ bits);
  }
  return h;
}

std::uint64_t digest(const std::vector<std::size_t>& values) {
  std::uint64_t h = 0x51ed270b27a2d3a1ULL;
  for (std::size_t v : values) h = mix64(h ^ v);
  return h;
}

/// What a step reports from its child: its result digest, a note, and its own and its input's time.
struct StepResult {
  std::uint64_t digest = 0;
  std::string note;
  double seconds = 0, input_seconds = 0;
};

/// Runs `step` in a forked child (a fresh copy of this process, so its peak RSS is the step's plus
/// what the parent held at the fork) and reads back its result through a pipe and its peak RSS
/// through wait4. \throw Error when the child fails
ScaleStep run_in_child(const std::string& name, const std::function<StepResult()>& step) {
  std::fflush(stdout);  // lines printed so far appear once, not again from the child
  std::fflush(stderr);
  int fds[2];
  if (::pipe(fds) != 0) throw Error("bench analyze: pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("bench analyze: fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    std::string text;
    int code = 0;
    try {
      const StepResult r = step();
      text = fmt::format("{:.6f} {:.6f} {} {}", r.seconds, r.input_seconds, r.digest, r.note);
    } catch (const std::exception& e) {
      text = std::string("error ") + e.what();
      code = 1;
    }
    const char* p = text.data();
    for (std::size_t left = text.size(); left > 0;) {
      const ssize_t put = ::write(fds[1], p, left);
      if (put <= 0) ::_exit(2);
      p += put;
      left -= static_cast<std::size_t>(put);
    }
    ::_exit(code);
  }
  ::close(fds[1]);
  std::string text;
  char buffer[4096];
  for (ssize_t got; (got = ::read(fds[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(got));
  ::close(fds[0]);
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || text.starts_with("error "))
    throw Error(fmt::format("bench analyze: step '{}' failed: {}", name, text.empty() ? "no output (killed?)" : text));
  ScaleStep s;
  s.name = name;
  unsigned long long h = 0;
  int consumed = 0;
  if (std::sscanf(text.c_str(), "%lf %lf %llu %n", &s.seconds, &s.input_seconds, &h, &consumed) < 3)
    throw Error("bench analyze: unreadable report of step '" + name + "': " + text);
  s.digest = h;
  s.note = text.substr(static_cast<std::size_t>(consumed));
  s.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
  return s;
}

/// A step on the synthetic matrix: the matrix is built inside the child (its time reported apart).
using MatrixStep = std::function<std::pair<std::uint64_t, std::string>(const DistanceMatrix&)>;

std::function<StepResult()> on_matrix(std::size_t n, std::uint64_t seed, const MatrixStep& step) {
  return [=] {
    const auto t0 = Clock::now();
    const DistanceMatrix d = scale_distance_matrix(n, seed);
    const double input = since(t0);
    const auto t1 = Clock::now();
    auto [h, note] = step(d);
    return StepResult{h, std::move(note), since(t1), input};
  };
}

/// The workload's shape: a generated chair of exactly kScaleParts parts (the first such of seed 2026).
StructureGraph workload_graph() {
  for (std::size_t index = 0; index < 1000; ++index) {
    GeneratedShape s = generate_shape(Category::Chair, ShapeOptions{}, shape_seed(2026, Category::Chair, index));
    if (s.graph.part_count() == kScaleParts) return std::move(s.graph);
  }
  throw Error("bench analyze: no generated chair has 12 parts");
}

/// Writes the workload as a consolidated all-pairs store: pair (i, j) ok with every energy equal to
/// the matrix entry and its stream correspondence as one-to-one part pairs, or failed where the
/// matrix misses it.
void write_workload_store(const fs::path& dir, std::size_t n, std::uint64_t seed) {
  StructureGraph graph = workload_graph();
  storage::AllPairsManifest m;
  m.method = "synthetic";
  m.seed = seed;
  m.parameters = fmt::format("workload=scale_workload\nworkload.seed={}\n", seed);
  m.tool_version = TOPOMORPH_VERSION;
  for (std::size_t i = 0; i < n; ++i) {
    graph.name = fmt::format("synthetic_{:05d}", i);
    m.shapes.push_back({graph.name, "synthetic/" + graph.name + ".json", storage::format_native_graph(graph),
                        static_cast<std::uint32_t>(graph.part_count())});
  }
  auto store = storage::AllPairsStore::open(dir, std::move(m), false);
  const DistanceMatrix d = scale_distance_matrix(n, seed);
  std::vector<storage::TaskRecord> batch;
  for_each_scale_correspondence(n, seed, [&](std::size_t a, std::size_t b, std::span<const PartPair> pairs, double) {
    const auto i = static_cast<std::uint32_t>(a), j = static_cast<std::uint32_t>(b);
    storage::PairRecord r;
    if (d.is_missing(a, b)) {
      r = storage::failed_pair_record(i, j, "synthetic workload: a missing pair");
    } else {
      r.source = i;
      r.target = j;
      r.ok = true;
      r.energy = r.energy_forward = r.energy_backward = r.deformation = d(a, b);
      r.connectivity = r.split = 0.0;
      for (std::size_t k = 0; k < pairs.size(); ++k)
        r.part_pairs.push_back({static_cast<std::uint32_t>(k), pairs[k].first.value, pairs[k].second.value,
                                static_cast<std::uint8_t>(storage::schema::MatchKind::OneToOne), 0, 0,
                                storage::schema::kNoPiece});
    }
    batch.push_back({pair_index(i, j, n), storage::encode_pair_record(r), 0.0});
    if (batch.size() == 8192) store.commit(std::exchange(batch, {}));
  });
  store.commit(std::move(batch));
  store.consolidate({});
}

}  // namespace

std::vector<ScaleStep> run_analysis_scale(const AnalysisScaleOptions& o, const std::function<void(const ScaleStep&)>& on_step) {
  TOPOMORPH_CHECK(o.shapes >= 3, "bench analyze: --shapes must be at least 3");
  TOPOMORPH_CHECK(!o.store || !o.work.empty(), "bench analyze: the store study needs a scratch folder");
  const std::size_t n = o.shapes;
  const std::uint64_t seed = o.seed;
  std::vector<std::pair<std::string, std::function<StepResult()>>> steps;
  if (!o.parts_only) {
    const std::vector<std::pair<std::string, MatrixStep>> on_d = {
        {"input matrix (digest only)",
         [](const DistanceMatrix& d) {
           return std::pair{digest(d.values()), std::string("n × n doubles")};
         }},
        {"medoid of the whole set",
         [](const DistanceMatrix& d) {
           std::vector<std::size_t> all(d.size());
           std::iota(all.begin(), all.end(), std::size_t{0});
           const Medoid m = medoid(d, all);
           return std::pair{digest(std::vector<std::size_t>{m.shape}), "shape " + std::to_string(m.shape)};
         }},
        {"medoids of 12 labelled groups",
         [](const DistanceMatrix& d) {
           std::vector<std::size_t> group(d.size());
           for (std::size_t i = 0; i < d.size(); ++i) group[i] = i % kScaleTypes;
           std::vector<std::size_t> out;
           for (const Medoid& m : group_medoids(d, group)) out.push_back(m.shape);
           return std::pair{digest(out), std::to_string(out.size()) + " medoids"};
         }},
        {"k-medoids k = 12 (FastPAM1)",
         [](const DistanceMatrix& d) {
           const KMedoidsResult r = k_medoids(d, {.k = kScaleTypes});
           return std::pair{digest(r.assignment), fmt::format("{} swaps, cost {:.6f}", r.swaps, r.cost)};
         }},
        {"MDS (2-D) + Kruskal stress-1",
         [](const DistanceMatrix& d) {
           const MdsResult r = embed_mds(d);
           std::vector<double> flat;
           for (const Vec2& p : r.points) flat.insert(flat.end(), {p.x(), p.y()});
           return std::pair{digest(flat), fmt::format("{} products, stress {:.6f}", r.products, kruskal_stress(d, r.points))};
         }},
        {"exploration map (MDS + Delaunay)",
         [](const DistanceMatrix& d) {
           const ExplorationMap m = exploration_map(d, {.max_edge_quantile = 0.5});
           std::vector<std::size_t> flat;
           for (const MapEdge& e : m.edges) flat.insert(flat.end(), {e.a, e.b});
           return std::pair{digest(flat), fmt::format("{} Delaunay edges, {} kept", m.delaunay_edge_count, m.edges.size())};
         }},
        {"shape clusters (avg link + silhouette)",
         [](const DistanceMatrix& d) {
           const ShapeClusters c = cluster_shapes(d);
           return std::pair{digest(c.cluster), fmt::format("{} clusters, silhouette {:.6f}", c.count, c.silhouette)};
         }},
        {"bridge graph + 1000 bridge paths",
         [](const DistanceMatrix& d) {
           const BridgeGraph g(d);
           std::vector<std::size_t> flat;
           Rng rng(3);
           for (int q = 0; q < 1000; ++q) {
             const auto a = static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(d.size()) - 1));
             auto c = static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(d.size()) - 2));
             if (c >= a) ++c;
             const BridgePath p = find_bridge(g, a, c, 3);
             flat.insert(flat.end(), p.shapes.begin(), p.shapes.end());
           }
           return std::pair{digest(flat), std::to_string(flat.size()) + " path shapes"};
         }},
        {"bridges from every shape (transitive)",
         [](const DistanceMatrix& d) {
           const BridgeGraph g(d);
           std::vector<double> costs;
           std::size_t found = 0;
           for (std::size_t s = 0; s < d.size(); ++s) {
             const BridgesFrom b = find_bridges_from(g, s, 3);
             double sum = 0;
             for (std::size_t t = 0; t < d.size(); ++t)
               if (b.found(t)) {
                 ++found;
                 sum += b.cost(t);
               }
             costs.push_back(sum);
           }
           return std::pair{digest(costs), fmt::format("{} ordered pairs with a bridge", found)};
         }},
    };
    for (const auto& [name, step] : on_d) steps.emplace_back(name, on_matrix(n, seed, step));
  }
  // Part clustering: the stream is generated pair by pair inside the child and never stored.
  steps.emplace_back("part clustering (MCL) of the graph", [n, seed, o] {
    PartGraphBuilder builder(std::vector<std::size_t>(n, kScaleParts), {.links_per_part = o.links_per_part});
    const auto t0 = Clock::now();
    for_each_scale_correspondence(n, seed, [&](std::size_t i, std::size_t j, std::span<const PartPair> pairs, double weight) {
      builder.add_pair(i, j, pairs, weight);
    });
    const double input = since(t0);
    const std::size_t streamed = builder.links_streamed();
    const PartGraph g = builder.build();
    const auto t1 = Clock::now();
    const PartClusters c = cluster_parts(g, o.mcl);
    const double seconds = since(t1);
    // The latent class of node v is its part / 2: the purity of the classes found.
    std::map<std::size_t, std::map<std::size_t, std::size_t>> counts;
    for (std::size_t v = 0; v < g.node_count(); ++v) ++counts[c.cluster[v]][g.part_of(v).index() / 2];
    std::size_t majority = 0;
    for (const auto& [k, by] : counts) {
      std::size_t best = 0;
      for (const auto& [cls, cnt] : by) best = std::max(best, cnt);
      majority += best;
    }
    return StepResult{
        digest(c.cluster),
        fmt::format("{} part pairs streamed, {} links kept, {} classes, {} iterations, purity {:.3f}", streamed, g.link_count(),
                    c.count, c.iterations, static_cast<double>(majority) / static_cast<double>(g.node_count())),
        seconds, input};
  });
  if (o.store) {
    const fs::path store = o.work / fmt::format("scale-store-{}", n);
    steps.emplace_back("write the workload store (allpairs records)", [=] {
      std::error_code ec;
      fs::remove_all(store, ec);
      const auto t0 = Clock::now();
      write_workload_store(store, n, seed);
      return StepResult{0, fmt::format("{} pairs, results.h5 {} MiB", pair_count(n), fs::file_size(store / "results.h5") >> 20),
                        since(t0), 0.0};
    });
    steps.emplace_back("topomorph analyze (every analysis)", [=] {
      AnalysisRunOptions a;
      a.results = store;
      a.quiet = true;
      const auto t0 = Clock::now();
      const AnalysisRunSummary s = run_analysis(a);
      const double seconds = since(t0);
      std::string slow;
      for (const auto& [step, t] : s.seconds)
        if (t >= 0.1 * seconds) slow += fmt::format("{}{} {:.1f} s", slow.empty() ? "" : ", ", step, t);
      const std::string hash = storage::file_hash(s.file);
      return StepResult{std::stoull(hash, nullptr, 16),
                        fmt::format("analysis.h5 {} MiB, {} pair records read; {}", s.file_bytes >> 20, s.pairs_read, slow),
                        seconds, 0.0};
    });
  }
  std::vector<ScaleStep> out;
  for (const auto& [name, step] : steps) {
    ScaleStep first = run_in_child(name, step);
    // The store is written once; every other step runs twice and must repeat its digest.
    if (name.starts_with("write the workload store")) {
      first.repeatable = true;
    } else {
      const ScaleStep second = run_in_child(name, step);
      first.repeatable = second.digest == first.digest;
    }
    if (on_step) on_step(first);
    out.push_back(std::move(first));
  }
  return out;
}

std::string scale_table_header(const AnalysisScaleOptions& o) {
  return fmt::format(
      "## Scale: n = {} shapes ({} pairs), one core, each step in a fresh process, run twice\n"
      "{:<44} {:>9} {:>9} {:>10}  {:<18}  {}\n",
      o.shapes, pair_count(o.shapes), "step", "time (s)", "input (s)", "peak MiB", "digest (run 1 = 2)", "result");
}

std::string scale_table_line(const ScaleStep& s) {
  return fmt::format("{:<44} {:>9.3f} {:>9.3f} {:>10.1f}  {:016x} {:<6} {}\n", s.name, s.seconds, s.input_seconds, s.peak_mib,
                     s.digest, s.repeatable ? "same" : "DIFFER", s.note);
}

}  // namespace topomorph::engine
