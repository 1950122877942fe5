// SPDX-License-Identifier: GPL-3.0-or-later
// Evaluation costs of the part abstractions (the inner loop of every energy evaluation).
#include <benchmark/benchmark.h>

#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

void BM_CurvePoint(benchmark::State& state) {
  const BSplineCurve c = testing::line_curve({0, 0, 0}, {1, 0.3, 0.2}, static_cast<std::size_t>(state.range(0)));
  double u = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.point(u));
    u = u > 1 ? 0 : u + 0.001;
  }
}
BENCHMARK(BM_CurvePoint)->Arg(8)->Arg(36);

void BM_SheetSample6x6(benchmark::State& state) {
  const BSplineSheet s = testing::flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(s.sample(6));
}
BENCHMARK(BM_SheetSample6x6)->Arg(4)->Arg(8);

}  // namespace
}  // namespace topomorph
