// SPDX-License-Identifier: GPL-3.0-or-later
// In-betweens: t = 0 is the source and t = 1 the target on every benchmark category and on the
// authors' chair pair; every emitted in-between is a valid graph; shared contacts stay closed.
#include "core/blend/inbetween.h"

#include <gtest/gtest.h>

#include "core/blend/blend_order.h"
#include "core/geotopo/correspond.h"
#include "core/graph/validate.h"
#include "core/synthetic/collection.h"
#include "storage/correspondence_txt.h"
#include "storage/shape_io.h"
#include "tests/core/blend/blend_fixtures.h"
#include "tests/support/shared_data.h"

namespace topomorph {
namespace {

using testing::worst_part_distance;

// Checks t = 0 against the source and t = 1 against the target (input frame mapped by the plan's
// frame), every part within 1% of the box diagonal, for the given order.
void expect_endpoints(const BlendPlan& plan, const BlendOrder& order, const std::string& what) {
  const InBetween start = evaluate_inbetween(plan, order, 0.0);
  std::vector<PartId> source_parts;
  for (BlendNodeId n : start.nodes) source_parts.push_back(plan.graph().nodes[n].source_part);
  const double source_diagonal = plan.source().bounding_box().diagonal().norm();
  EXPECT_LE(worst_part_distance(start.graph, plan.source(), source_parts), 0.01 * source_diagonal) << what << " at t = 0";
  for (std::size_t i = 0; i < start.graph.part_count(); ++i)
    EXPECT_EQ(start.graph.parts[PartId(i)].name, plan.source().parts[source_parts[i]].name) << what;

  StructureGraph target = plan.target_input();
  target.transform(plan.frame().target_to_source);
  const InBetween end = evaluate_inbetween(plan, order, 1.0);
  std::vector<PartId> target_parts;
  for (BlendNodeId n : end.nodes) target_parts.push_back(plan.graph().nodes[n].target_part);
  const double target_diagonal = target.bounding_box().diagonal().norm();
  EXPECT_LE(worst_part_distance(end.graph, target, target_parts), 0.01 * target_diagonal) << what << " at t = 1";
  EXPECT_TRUE(start.scores.is_plausible()) << what;
  EXPECT_TRUE(end.scores.is_plausible()) << what;
}

void expect_valid_along(const BlendPlan& plan, const BlendOrder& order, std::size_t samples, const std::string& what) {
  for (std::size_t k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(samples);
    const InBetween ib = evaluate_inbetween(plan, order, t);
    const auto issues = validate(ib.graph);
    EXPECT_TRUE(issues.empty()) << what << " at t = " << t << ": " << (issues.empty() ? "" : issues.front().text());
    EXPECT_EQ(ib.nodes.size(), ib.graph.part_count());
    for (const Part& p : ib.graph.parts)
      for (const Vec3& c : p.controls()) ASSERT_TRUE(c.allFinite()) << what;
  }
}

TEST(InBetween, EndpointsReproduceTheInputsOnEveryBenchmarkCategory) {
  CollectionSpec spec;
  spec.count = 3;
  const std::vector<CollectionShape> shapes = generate_collection(spec);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j) {
      if (shapes[i].category != shapes[j].category || shapes[j].index != (shapes[i].index + 1) % spec.count) continue;
      const GeoTopoResult r = correspond(shapes[i].shape.graph, shapes[j].shape.graph);
      const BlendPlan plan(shapes[i].shape.graph, shapes[j].shape.graph, r.correspondence);
      const std::string what = shapes[i].name + " -> " + shapes[j].name;
      expect_endpoints(plan, default_blend_order(plan), what + " (default order)");
      expect_endpoints(plan, random_blend_order(plan, 99), what + " (random order)");
      expect_valid_along(plan, default_blend_order(plan), 10, what);
      expect_valid_along(plan, random_blend_order(plan, 7), 10, what + " (random order)");
      ++pairs;
    }
  EXPECT_EQ(pairs, 15u);
}

TEST(InBetween, EndpointsReproduceTheAuthorsChairPair) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const StructureGraph source = storage::read_shape(dir / "Source" / "SimpleChair1.xml", {.load_meshes = false});
  const StructureGraph target = storage::read_shape(dir / "Target" / "shortChair01.xml", {.load_meshes = false});
  const Correspondence c = resolve_names(storage::read_correspondence_txt(dir / "correspondence.txt"), source, target);
  const BlendPlan plan(source, target, c);
  expect_endpoints(plan, default_blend_order(plan), "chair pair (default order)");
  expect_endpoints(plan, reversed_blend_order(plan), "chair pair (reversed order)");
  expect_valid_along(plan, default_blend_order(plan), 40, "chair pair");
  // Back → {BarTop, BarMiddle, BarBottom} is a file's 1 → 3: a clone split with a split source.
  const BlendNodeId back = plan.graph().node_of_source_part[source.part_id("Back")];
  EXPECT_EQ(plan.graph().nodes[back].role, NodeRole::SplitSource);
  EXPECT_EQ(plan.graph().families[plan.graph().nodes[back].family].pieces.size(), 3u);
  EXPECT_EQ(plan.graph().families[plan.graph().nodes[back].family].form, SplitForm::Clone);
  // The four SeatBars are unmatched: they shrink.
  std::size_t shrinking = 0;
  for (const Part& p : source.parts) {
    const NodeRole role = plan.graph().nodes[plan.graph().node_of_source_part[source.part_id(p.name)]].role;
    if (p.name.rfind("SeatBar", 0) == 0) {
      EXPECT_EQ(role, NodeRole::Shrink) << p.name;
      ++shrinking;
    }
  }
  EXPECT_EQ(shrinking, 4u);
}

TEST(InBetween, HandBuiltPairsKeepSharedContactsClosedAlongTheDefaultPath) {
  for (const auto& [name, pair] :
       std::vector<std::pair<std::string, testing::BlendPair>>{{"grow", testing::grow_pair()},
                                                               {"shrink", testing::shrink_pair()},
                                                               {"clone split", testing::split_clone_pair()},
                                                               {"cut split", testing::split_cut_pair()},
                                                               {"merge", testing::merge_pair()},
                                                               {"rail", testing::rail_pair()}}) {
    const BlendPlan plan(pair.source, pair.target, pair.correspondence);
    const BlendOrder order = default_blend_order(plan);
    expect_endpoints(plan, order, name);
    expect_valid_along(plan, order, 24, name);
    for (int k = 0; k <= 24; ++k) {
      const InBetween ib = evaluate_inbetween(plan, order, k / 24.0);
      EXPECT_LE(ib.scores.contact, 1e-3) << name << " at t = " << k / 24.0;
      EXPECT_FALSE(ib.scores.contact_rejected) << name;
    }
  }
}

TEST(InBetween, EveryTimeOfAnOrderIsDeterministic) {
  const testing::BlendPair pair = testing::split_clone_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendOrder order = random_blend_order(plan, 5);
  for (double t : {0.1, 0.37, 0.5, 0.93}) {
    const InBetween a = evaluate_inbetween(plan, order, t);
    const InBetween b = evaluate_inbetween(plan, order, t);
    EXPECT_EQ(a.graph, b.graph);
    EXPECT_EQ(a.scores, b.scores);
  }
}

TEST(InBetween, PartsCarryTheirNodesPhasesAndPlacement) {
  const testing::BlendPair pair = testing::grow_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendOrder order = default_blend_order(plan);
  const InBetween ib = evaluate_inbetween(plan, order, 0.5);
  ASSERT_EQ(ib.phases.size(), ib.graph.part_count());
  ASSERT_EQ(ib.placement.size(), ib.graph.part_count());
  EXPECT_EQ(ib.local_t.size(), plan.graph().nodes.size());
  for (std::size_t i = 0; i < ib.nodes.size(); ++i) {
    const double lt = ib.local_t[ib.nodes[i]];
    const PartPhase expected = lt <= 0.0 ? PartPhase::Source : (lt >= 1.0 ? PartPhase::Target : PartPhase::Blending);
    EXPECT_EQ(ib.phases[i], expected) << ib.graph.parts[PartId(i)].name;
  }
}

}  // namespace
}  // namespace topomorph
