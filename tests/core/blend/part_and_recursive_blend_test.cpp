// SPDX-License-Identifier: GPL-3.0-or-later
// Part blending (thesis §5.1.1) and recursive blending (thesis §4.5).
#include <gtest/gtest.h>

#include "core/blend/blend_order.h"
#include "core/blend/part_blend.h"
#include "core/blend/recursive_blend.h"
#include "core/common/errors.h"
#include "core/graph/validate.h"
#include "tests/core/blend/blend_fixtures.h"

namespace topomorph {
namespace {

const Part& part_named(const StructureGraph& g, const std::string& name) { return g.parts[g.part_id(name)]; }

TEST(PartBlend, BlendsOnlyTheSelectedPartsAndTheirPartners) {
  const testing::BlendPair pair = testing::grow_pair();  // the target table is shorter and narrower
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const PartId leg = pair.source.part_id("leg_a");
  const PartId selection[] = {leg};
  const InBetween start = blend_parts(plan, selection, 0.0);
  EXPECT_EQ(start.graph.part_count(), pair.source.part_count());
  const InBetween half = blend_parts(plan, selection, 0.5);
  const InBetween full = blend_parts(plan, selection, 1.0);
  EXPECT_TRUE(validate(full.graph).empty());
  // The top stays exactly where the source has it.
  EXPECT_EQ(part_named(half.graph, "top").geometry, part_named(pair.source, "top").geometry);
  EXPECT_EQ(part_named(full.graph, "top").geometry, part_named(pair.source, "top").geometry);
  // Every leg (the selected one's rotation group) takes the target's length, and still meets the top.
  const double target_length = part_named(pair.target, "leg_a").curve().length();
  for (const char* name : {"leg_a", "leg_b", "leg_c", "leg_d"}) {
    EXPECT_NEAR(part_named(full.graph, name).curve().length(), target_length, 0.01 * target_length) << name;
    EXPECT_NE(part_named(half.graph, name).geometry, part_named(pair.source, name).geometry) << name;
  }
  EXPECT_FALSE(full.scores.contact_rejected);
  // The stretcher exists only in the target: part blending never grows parts.
  EXPECT_FALSE(full.graph.find_part("stretcher").has_value());
  EXPECT_EQ(part_blend_order(plan, selection).slots.size(), 1u);
  const PartId unknown[] = {PartId(99)};
  EXPECT_THROW((void)blend_parts(plan, unknown, 0.5), NotFound);
  EXPECT_THROW((void)blend_parts(plan, selection, -0.1), InvalidInput);
}

TEST(RecursiveBlend, ComposesCorrespondencesByTransitivity) {
  // Thesis §4.5: {a↔b1, a↔b2, a↔b3, a↔b4, c↔b1, c↔b2, d↔b3, d↔b4} implies {a↔c, a↔d}.
  Correspondence a_to_b, c_to_b;
  a_to_b.matches.push_back({{PartId(0)}, {PartId(1), PartId(2), PartId(3), PartId(4)}});
  c_to_b.matches.push_back({{PartId(0)}, {PartId(1), PartId(2)}});  // c
  c_to_b.matches.push_back({{PartId(1)}, {PartId(3), PartId(4)}});  // d
  const Correspondence a_to_cd = compose(a_to_b, reversed(c_to_b));
  ASSERT_EQ(a_to_cd.matches.size(), 1u);
  EXPECT_EQ(a_to_cd.matches[0].source, std::vector<PartId>{PartId(0)});
  EXPECT_EQ(a_to_cd.matches[0].target, (std::vector<PartId>{PartId(0), PartId(1)}));
}

TEST(RecursiveBlend, AnInBetweenBlendsOnWithItsInferredCorrespondence) {
  const testing::BlendPair pair = testing::split_clone_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendOrder order = default_blend_order(plan);
  // Mid-split: the three bars are pieces of the panel.
  double t = 0.0;
  for (std::size_t k = 0; k < order.slots.size(); ++k)
    if (plan.ops()[order.slots[k].front()].kind == BlendOpKind::Split)
      t = (static_cast<double>(k) + 0.5) / static_cast<double>(order.slots.size());
  const InBetween ib = evaluate_inbetween(plan, order, t);
  const Correspondence to_source = correspondence_to_source(plan, ib);
  const Correspondence to_target = correspondence_to_target(plan, ib);
  // The bars all come from the panel: one 3 → 1 match to the source.
  bool bars_to_panel = false;
  for (const PartMatch& m : to_source.matches)
    if (m.target == std::vector<PartId>{pair.source.part_id("panel")}) bars_to_panel = m.source.size() == 3;
  EXPECT_TRUE(bars_to_panel);
  EXPECT_EQ(to_target.pairs().size(), ib.graph.part_count());  // every part maps to exactly its target part
  // The in-between is the source of a new blend towards the target: its ends are the in-between and
  // the target again.
  const BlendPlan next(ib.graph, pair.target, to_target);
  const InBetween again = evaluate_inbetween(next, default_blend_order(next), 0.0);
  std::vector<PartId> same;
  for (BlendNodeId n : again.nodes) same.push_back(next.graph().nodes[n].source_part);
  EXPECT_LE(testing::worst_part_distance(again.graph, ib.graph, same), 1e-9);
  const InBetween end = evaluate_inbetween(next, default_blend_order(next), 1.0);
  std::vector<PartId> target_parts;
  for (BlendNodeId n : end.nodes) target_parts.push_back(next.graph().nodes[n].target_part);
  StructureGraph target = next.target_input();
  target.transform(next.frame().target_to_source);
  EXPECT_LE(testing::worst_part_distance(end.graph, target, target_parts), 0.01 * target.bounding_box().diagonal().norm());
}

}  // namespace
}  // namespace topomorph
