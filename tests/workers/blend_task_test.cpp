// SPDX-License-Identifier: GPL-3.0-or-later
// The blend task: (pair, path) ids, seeds, and records equal to the core's blend_path.
#include "workers/blend_task.h"

#include <gtest/gtest.h>

#include "core/common/rng.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

TEST(BlendTask, IdsRoundTripAndSeedsFollowTheTaskId) {
  for (std::uint64_t pair : {0ull, 7ull, 123456789ull})
    for (std::uint64_t path : {0ull, 3ull, 19ull}) {
      const TaskId id = workers::blend_task_id(pair, path, 20);
      const workers::BlendTask t = workers::blend_task_at(id, 20);
      EXPECT_EQ(t.pair, pair);
      EXPECT_EQ(t.path, path);
      EXPECT_EQ(workers::blend_path_seed({.seed = 5}, t), task_seed(5, id.value));
    }
  EXPECT_GT(workers::blend_task_id(300000000ull, 19, 20).value, std::uint64_t{1} << 32);  // 64-bit ids
}

TEST(BlendTask, RecordsAreTheCoresPathAndFailuresCarryTheirMessage) {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  Correspondence c;
  c.matches.push_back({{chair.part_id("seat")}, {table.part_id("top")}});
  workers::BlendParameters parameters{.seed = 11, .options = {.paths = 4, .inbetweens = 5, .distinct = 0}};
  const workers::PreparedBlendPair pair = workers::prepare_blend_pair(chair, table, c, parameters);
  ASSERT_TRUE(pair.plan) << pair.error;
  const workers::BlendTask task = workers::blend_task_at(workers::blend_task_id(0, 2, 4), 4);
  const workers::BlendPathRecord r = workers::run_blend_task(task, pair, parameters);
  ASSERT_TRUE(r.ok) << r.error;
  BlendOptions options = parameters.options;
  options.describe = true;
  const BlendPath expected = blend_path(*pair.plan, 2, task_seed(11, 2), options);
  EXPECT_EQ(r.path.order, expected.order);
  ASSERT_EQ(r.path.inbetweens.size(), expected.inbetweens.size());
  for (std::size_t i = 0; i < expected.inbetweens.size(); ++i) {
    EXPECT_EQ(r.path.inbetweens[i].graph, expected.inbetweens[i].graph);
    EXPECT_TRUE(r.path.inbetweens[i].descriptor.has_value());
  }
  Correspondence bad = c;
  bad.matches.push_back({{PartId(40)}, {PartId(0)}});
  const workers::PreparedBlendPair failed = workers::prepare_blend_pair(chair, table, bad, parameters);
  EXPECT_FALSE(failed.plan);
  EXPECT_NE(failed.error.find("simple_chair -> simple_table"), std::string::npos) << failed.error;
  const workers::BlendPathRecord f = workers::run_blend_task(task, failed, parameters);
  EXPECT_FALSE(f.ok);
  EXPECT_EQ(f.error, failed.error);
}

}  // namespace
}  // namespace topomorph
