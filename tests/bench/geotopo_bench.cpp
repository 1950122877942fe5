// SPDX-License-Identifier: GPL-3.0-or-later
// GeoTopo speed (issue 4 "Speed"): per-pair time of correspond() (both directions × turn = four beam
// searches, one thread) with the incremental energy and with the full-recompute oracle, and one
// candidate's energy evaluation both ways, side by side.
#include <benchmark/benchmark.h>

#include "core/geotopo/beam_search.h"
#include "core/geotopo/correspond.h"
#include "core/synthetic/collection.h"
#include "storage/shape_io.h"
#include "tests/support/graph_builders.h"
#include "tests/support/shared_data.h"

namespace topomorph {
namespace {

struct Pair {
  StructureGraph source, target;
};

// 0: simple chair → simple table; 1..5: the first two procedural shapes of each category;
// 6: the authors' chair pair (when ../shared/data is present, else the simple pair again).
Pair pair_of(int which) {
  if (which == 0) return {testing::simple_chair(), testing::simple_table()};
  if (which >= 1 && which <= 5) {
    const Category c = kAllCategories[static_cast<std::size_t>(which - 1)];
    const ShapeOptions o;
    return {generate_shape(c, o, shape_seed(2026, c, 0)).graph, generate_shape(c, o, shape_seed(2026, c, 1)).graph};
  }
  if (const auto dir = testing::chair_pair_dir())
    return {storage::read_shape(*dir / "Source" / "SimpleChair1.xml"), storage::read_shape(*dir / "Target" / "shortChair01.xml")};
  return pair_of(0);
}

const char* pair_name(int which) {
  static const char* names[] = {"simple", "chair", "table", "bed", "velocipede", "airplane", "authors_chair"};
  return names[which];
}

void BM_CorrespondPair(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const bool incremental = state.range(1) != 0;
  const Pair p = pair_of(which);
  const GeoTopoOptions options{.incremental_energy = incremental, .keep_deformed = false};
  const PreparedShape s(p.source, options), t(p.target, options);
  std::size_t evaluations = 0;
  for (auto _ : state) {
    const GeoTopoResult r = correspond(s, t, options);
    evaluations += r.trace.energy_evaluations;
    benchmark::DoNotOptimize(r.energy);
  }
  state.SetLabel(std::string(pair_name(which)) + (incremental ? " incremental" : " full-oracle"));
  state.counters["evals/s"] = benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
  state.counters["parts"] = static_cast<double>(p.source.part_count() + p.target.part_count());
}
BENCHMARK(BM_CorrespondPair)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6}, {1, 0}})->Unit(benchmark::kMillisecond);

// One candidate evaluation as the search does it: copy the parent state, assign the next group
// (deform-to-fit + propagation), evaluate. `mode` 1 = incremental, 0 = full oracle; the copy and
// assignment are the same in both, so the difference is the energy alone.
void BM_CandidateEnergy(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const bool incremental = state.range(1) != 0;
  const Pair p = pair_of(which);
  const ShapeSamples s(p.source), t(p.target);
  EnergyContext ctx;
  ctx.source = &s;
  ctx.target = &t;
  EnergyScratch scratch;
  // Parent: the first half of the groups assigned to target group 0..; child assigns the next one.
  DeformedShape parent(s);
  const auto& order = s.search_order();
  const std::size_t half = order.size() / 2;
  for (std::size_t i = 0; i < half; ++i) apply_assignment(s, t, {order[i], SearchGroupId(i % t.groups().size())}, parent, true);
  (void)evaluate_energy(ctx, parent, scratch);
  DeformedShape child = parent;
  const GroupAssignment next{order[half], SearchGroupId(half % t.groups().size())};
  apply_assignment(s, t, next, child, true);
  const DeformedShape moved = child;  // moved flags set, caches of the parent
  DeformedShape work = moved;
  for (auto _ : state) {
    work = moved;
    if (incremental) {
      benchmark::DoNotOptimize(evaluate_energy(ctx, work, scratch).total);
    } else {
      benchmark::DoNotOptimize(evaluate_energy_full(ctx, work).total);
    }
  }
  state.SetLabel(std::string(pair_name(which)) + (incremental ? " incremental" : " full-oracle"));
}
BENCHMARK(BM_CandidateEnergy)->ArgsProduct({{0, 1, 4, 6}, {1, 0}})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace topomorph
