// SPDX-License-Identifier: GPL-3.0-or-later
// The GeoTopo path of workers/correspondence_task.h: the record carries correspond()'s answer.
#include <gtest/gtest.h>

#include "core/geotopo/correspond.h"
#include "tests/support/graph_builders.h"
#include "workers/correspondence_task.h"

namespace topomorph {
namespace {

TEST(CorrespondenceTaskGeoTopo, RecordMatchesCorrespond) {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  const workers::CorrespondenceRecord r = workers::run_correspondence_task({TaskId(7), ShapeId(0), ShapeId(1)}, chair, table, {});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.method, workers::MatchMethod::GeoTopo);
  const GeoTopoResult g = correspond(chair, table);
  EXPECT_EQ(r.energy, g.energy);
  EXPECT_EQ(r.energy_forward, g.energy_forward);
  EXPECT_EQ(r.energy_backward, g.energy_backward);
  EXPECT_EQ(r.reversed, g.reversed);
  EXPECT_EQ(r.correspondence, g.correspondence);
  EXPECT_EQ(r.terms.deformation, g.terms.deformation);
  EXPECT_EQ(r.unmatched_target, g.unmatched_target);
}

TEST(CorrespondenceTaskGeoTopo, BadInputComesBackAsAFailedRecord) {
  StructureGraph empty;
  empty.name = "nothing";
  const workers::CorrespondenceRecord r =
      workers::run_correspondence_task({TaskId(8), ShapeId(0), ShapeId(1)}, empty, testing::simple_chair(), {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("nothing"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace topomorph
