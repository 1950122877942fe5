// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of workers/prepared_shapes.h: a shape prepared once per process gives the same records as
// one prepared for every pair, under any memory budget and from many threads at once.
#include "workers/prepared_shapes.h"

#include <gtest/gtest.h>

#include <thread>

#include "core/synthetic/collection.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using namespace topomorph::workers;

std::vector<StructureGraph> shapes() {
  CollectionSpec spec;
  spec.categories = {Category::Chair, Category::Table};
  spec.count = 2;
  spec.seed = 11;
  std::vector<StructureGraph> out;
  for (auto& s : generate_collection(spec)) out.push_back(std::move(s.shape.graph));
  StructureGraph broken = testing::simple_chair();
  broken.name = "broken";
  broken.parts[PartId(0u)].controls()[0] = Vec3(std::nan(""), 0, 0);
  out.push_back(std::move(broken));
  return out;
}

/// The deterministic part of a record (wall time left out).
void expect_same(const CorrespondenceRecord& a, const CorrespondenceRecord& b) {
  EXPECT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.error, b.error);
  if (!a.ok || !b.ok) return;  // failed records carry NaN energies
  EXPECT_EQ(a.energy, b.energy);
  EXPECT_EQ(a.energy_forward, b.energy_forward);
  EXPECT_EQ(a.energy_backward, b.energy_backward);
  EXPECT_EQ(a.reversed, b.reversed);
  EXPECT_EQ(a.target_quarter_turns, b.target_quarter_turns);
  EXPECT_EQ(a.terms, b.terms);
  EXPECT_EQ(a.correspondence, b.correspondence);
  EXPECT_EQ(a.unmatched_source, b.unmatched_source);
  EXPECT_EQ(a.unmatched_target, b.unmatched_target);
}

class PreparedShapesFor : public ::testing::TestWithParam<MatchMethod> {};

TEST_P(PreparedShapesFor, GiveTheRecordsOfPerPairPreparationAtAnyBudgetAndThreadCount) {
  const auto graphs = shapes();
  CorrespondenceParameters parameters;
  parameters.method = GetParam();
  const std::size_t n = graphs.size();
  std::vector<CorrespondenceRecord> expected;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j)
        expected.push_back(
            run_correspondence_task({TaskId(expected.size()), ShapeId(i), ShapeId(j)}, graphs[i], graphs[j], parameters));
  for (std::size_t budget : {std::size_t{0}, std::size_t{1}}) {  // unbounded, and one shape at a time
    PreparedShapeCache cache(graphs, parameters, budget);
    for (std::size_t threads : {1u, 3u}) {
      std::vector<CorrespondenceRecord> got(expected.size());
      std::vector<std::thread> pool;
      for (std::size_t t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
          std::size_t k = 0;
          for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j) {
              if (i == j) continue;
              if (k % threads == t)
                got[k] = run_correspondence_task({TaskId(k), ShapeId(i), ShapeId(j)}, *cache.get(ShapeId(i)),
                                                 *cache.get(ShapeId(j)), parameters);
              ++k;
            }
        });
      for (auto& th : pool) th.join();
      for (std::size_t k = 0; k < expected.size(); ++k) expect_same(got[k], expected[k]);
    }
    const auto stats = cache.stats();
    if (budget == 0) {
      EXPECT_EQ(stats.preparations, n) << "each shape prepared once";
    } else {
      EXPECT_GT(stats.preparations, n) << "a budget of one byte keeps one shape";
      EXPECT_LE(stats.bytes_held, stats.peak_bytes);
    }
    EXPECT_GT(stats.peak_bytes, 0u);
  }
  // A shape that cannot be prepared fails every task it is in, naming it.
  EXPECT_FALSE(expected.back().ok);
  EXPECT_NE(expected.back().error.find("broken"), std::string::npos) << expected.back().error;
}

INSTANTIATE_TEST_SUITE_P(Matchers, PreparedShapesFor, ::testing::Values(MatchMethod::GeoTopo, MatchMethod::Baseline),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(PreparedShapes, HoldNoMeshesAndEveryAlignmentOfAMirroredShape) {
  const auto graphs = shapes();
  const PreparedInputs p = prepare_inputs(graphs[0], {});
  ASSERT_TRUE(p.geotopo) << p.error;
  EXPECT_TRUE(graphs[0].parts[PartId(0u)].mesh.has_value()) << "generated parts carry meshes";
  for (const Part& part : p.geotopo->input().parts) EXPECT_FALSE(part.mesh.has_value());
  for (const Part& part : p.geotopo->upright().graph().parts) EXPECT_FALSE(part.mesh.has_value());
  EXPECT_EQ(p.geotopo->has_quarter_turns(), p.geotopo->upright().mirror_axis() >= 0);
  EXPECT_GT(p.memory_bytes(), 1000u);
}

}  // namespace
}  // namespace topomorph
