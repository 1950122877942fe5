// SPDX-License-Identifier: GPL-3.0-or-later
// workers::run_correspondence_task: records for each method, failures carried in the record.
#include "workers/correspondence_task.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/errors.h"
#include "scheduler/local_executor.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;
using workers::CorrespondenceParameters;
using workers::CorrespondenceRecord;
using workers::CorrespondenceTask;
using workers::MatchMethod;

TEST(CorrespondenceTask, MethodNames) {
  EXPECT_EQ(workers::parse_match_method("baseline"), MatchMethod::Baseline);
  EXPECT_EQ(workers::parse_match_method("geotopo"), MatchMethod::GeoTopo);
  EXPECT_STREQ(workers::to_string(MatchMethod::Baseline), "baseline");
  EXPECT_STREQ(workers::to_string(MatchMethod::GeoTopo), "geotopo");
  EXPECT_THROW((void)workers::parse_match_method("magic"), InvalidInput);
}

TEST(CorrespondenceTask, BaselineRecord) {
  const StructureGraph chair = simple_chair(), table = simple_table();
  const CorrespondenceRecord r =
      workers::run_correspondence_task({TaskId(7), ShapeId(1), ShapeId(2)}, chair, table, {.method = MatchMethod::Baseline});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.id, TaskId(7));
  EXPECT_EQ(r.source, ShapeId(1));
  EXPECT_EQ(r.target, ShapeId(2));
  EXPECT_EQ(r.method, MatchMethod::Baseline);
  EXPECT_TRUE(std::isfinite(r.energy));
  EXPECT_EQ(r.energy_forward, r.energy);
  EXPECT_EQ(r.energy_backward, r.energy);
  EXPECT_EQ(r.unmatched_source, unmatched_source(r.correspondence, chair));
  EXPECT_EQ(r.unmatched_target, unmatched_target(r.correspondence, table));
  EXPECT_GE(r.seconds, 0.0);
  // Self match: identity, no unmatched parts.
  const CorrespondenceRecord self =
      workers::run_correspondence_task({TaskId(0), ShapeId(0), ShapeId(0)}, chair, chair, {.method = MatchMethod::Baseline});
  ASSERT_TRUE(self.ok);
  EXPECT_EQ(self.correspondence.pairs().size(), chair.part_count());
  EXPECT_TRUE(self.unmatched_source.empty());
  EXPECT_TRUE(self.unmatched_target.empty());
}

TEST(CorrespondenceTask, GeoTopoRunsThroughTheTask) {
  const StructureGraph chair = simple_chair();
  const CorrespondenceRecord r =
      workers::run_correspondence_task({TaskId(3), ShapeId(0), ShapeId(1)}, chair, chair, {.method = MatchMethod::GeoTopo});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.energy, 0.0, 1e-9);
  EXPECT_EQ(r.correspondence.pairs().size(), chair.part_count());
  EXPECT_TRUE(r.unmatched_source.empty());
}

TEST(CorrespondenceTask, FailuresComeBackInTheRecord) {
  StructureGraph empty;
  empty.name = "nothing";
  const CorrespondenceRecord r = workers::run_correspondence_task({TaskId(4), ShapeId(0), ShapeId(1)}, empty, simple_chair(),
                                                                  {.method = MatchMethod::Baseline});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("nothing"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("simple_chair"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("task 4"), std::string::npos) << r.error;
  EXPECT_TRUE(r.correspondence.matches.empty());
  EXPECT_TRUE(std::isnan(r.energy));
}

TEST(CorrespondenceTask, SameRecordsAtEveryThreadCount) {
  const std::vector<StructureGraph> shapes{simple_chair(), simple_table(), single_part_graph(), disconnected_graph()};
  std::vector<CorrespondenceTask> tasks;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j)
      if (i != j) tasks.push_back({TaskId(tasks.size()), ShapeId(i), ShapeId(j)});
  const auto run = [&](std::size_t threads) {
    const scheduler::LocalExecutor executor(threads);
    return executor.map(tasks, [&](const CorrespondenceTask& t) {
      return workers::run_correspondence_task(t, shapes[t.source.index()], shapes[t.target.index()],
                                              {.method = MatchMethod::Baseline});
    });
  };
  const auto serial = run(1);
  for (std::size_t threads : {2u, 4u}) {
    const auto parallel = run(threads);
    ASSERT_EQ(parallel.size(), serial.size());
    for (std::size_t k = 0; k < serial.size(); ++k) {
      EXPECT_TRUE(parallel[k].ok) << parallel[k].error;
      EXPECT_EQ(parallel[k].correspondence, serial[k].correspondence);
      EXPECT_EQ(parallel[k].energy, serial[k].energy);
    }
  }
}

}  // namespace
}  // namespace topomorph
