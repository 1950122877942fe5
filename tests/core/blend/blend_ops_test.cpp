// SPDX-License-Identifier: GPL-3.0-or-later
// Blend operations on hand-built pairs (thesis §4.4.3, §4.4.5): grow, shrink, split (clone and cut),
// merge, seeds, morphs and orders.
#include <gtest/gtest.h>

#include "core/blend/blend_order.h"
#include "core/blend/geometry_util.h"
#include "core/blend/inbetween.h"
#include "tests/core/blend/blend_fixtures.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

// The in-between part holding node n, or nullptr when n is absent.
const Part* part_of(const InBetween& ib, BlendNodeId n) {
  for (std::size_t i = 0; i < ib.nodes.size(); ++i)
    if (ib.nodes[i] == n) return &ib.graph.parts[PartId(i)];
  return nullptr;
}

BlendNodeId node_named(const BlendPlan& plan, const std::string& name) {
  for (BlendNodeId n : plan.graph().nodes.ids())
    if (plan.graph().nodes[n].name == name) return n;
  return {};
}

// Global time at which op `op` has local time `lt` under `order`.
double time_of(const BlendOrder& order, BlendOpId op, double lt) {
  for (std::size_t k = 0; k < order.slots.size(); ++k)
    for (BlendOpId o : order.slots[k])
      if (o == op) return (static_cast<double>(k) + lt) / static_cast<double>(order.slots.size());
  return -1.0;
}

TEST(BlendOps, GrowStartsAsAPointOnItsSeedAndEndsAsTheTargetPart) {
  const testing::BlendPair pair = testing::grow_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendNodeId bar = node_named(plan, "stretcher");
  ASSERT_TRUE(bar.is_valid());
  EXPECT_EQ(plan.graph().nodes[bar].role, NodeRole::Grow);
  const BlendOp& op = plan.ops()[plan.op_of(bar)];
  EXPECT_EQ(op.kind, BlendOpKind::Grow);
  // Its two contacts are on two legs of one symmetry group: two handles from the central joint.
  const NullSeed* seed = plan.seed_of(bar);
  ASSERT_NE(seed, nullptr);
  EXPECT_EQ(seed->kind, SeedKind::TwoHandles);
  const BlendOrder order = default_blend_order(plan);
  EXPECT_EQ(order.slots.back(), std::vector<BlendOpId>{plan.op_of(bar)});  // grows come last
  const InBetween before = evaluate_inbetween(plan, order, time_of(order, plan.op_of(bar), 0.0));
  EXPECT_EQ(part_of(before, bar), nullptr);  // not yet grown: absent
  const InBetween early = evaluate_inbetween(plan, order, time_of(order, plan.op_of(bar), 0.05));
  const Part* small = part_of(early, bar);
  ASSERT_NE(small, nullptr);
  const double full = std::get<BSplineCurve>(*plan.graph().nodes[bar].after).length();
  EXPECT_LT(small->curve().length(), 0.1 * full);
  const InBetween mid = evaluate_inbetween(plan, order, time_of(order, plan.op_of(bar), 0.5));
  // Its ends slide along the structure from the central joint (over the top, between the legs).
  const double half = part_of(mid, bar)->curve().length();
  EXPECT_GT(half, small->curve().length());
  EXPECT_LT(half, full);
  // While it grows it stays on the structure: its two ends touch the legs it grows along.
  for (const InBetween* ib : {&early, &mid}) {
    std::size_t attached = 0;
    for (const Contact& c : ib->graph.contacts)
      if (ib->graph.parts[c.a].name == "stretcher" || ib->graph.parts[c.b].name == "stretcher") {
        const Vec3 pa = ib->graph.parts[c.a].point(c.middle_a().u, c.middle_a().v);
        const Vec3 pb = ib->graph.parts[c.b].point(c.middle_b().u, c.middle_b().v);
        EXPECT_LT((pa - pb).norm(), 1e-3);
        ++attached;
      }
    EXPECT_EQ(attached, 2u);
  }
}

TEST(BlendOps, ShrinkFoldsThePartToItsSeedAndRemovesIt) {
  const testing::BlendPair pair = testing::shrink_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendNodeId bar = node_named(plan, "stretcher");
  EXPECT_EQ(plan.graph().nodes[bar].role, NodeRole::Shrink);
  const BlendOrder order = default_blend_order(plan);
  EXPECT_EQ(order.slots.front(), std::vector<BlendOpId>{plan.op_of(bar)});  // shrinks come first
  const double full = std::get<BSplineCurve>(*plan.graph().nodes[bar].before).length();
  const InBetween late = evaluate_inbetween(plan, order, time_of(order, plan.op_of(bar), 0.9));
  EXPECT_LT(part_of(late, bar)->curve().length(), 0.2 * full);
  const InBetween gone = evaluate_inbetween(plan, order, time_of(order, plan.op_of(bar), 1.0));
  EXPECT_EQ(part_of(gone, bar), nullptr);
}

TEST(BlendOps, CloneSplitReplacesTheSourceByPiecesThatMorphApart) {
  const testing::BlendPair pair = testing::split_clone_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendNodeId panel = node_named(plan, "panel");
  const BlendOp& op = plan.ops()[plan.op_of(panel)];
  EXPECT_EQ(op.kind, BlendOpKind::Split);
  EXPECT_EQ(op.nodes.size(), 4u);  // the panel and its three bars run together
  const BlendOrder order = default_blend_order(plan);
  const InBetween before = evaluate_inbetween(plan, order, time_of(order, plan.op_of(panel), 0.0));
  ASSERT_NE(part_of(before, panel), nullptr);
  EXPECT_FALSE(part_of(before, panel)->is_curve());  // still the panel sheet
  const InBetween during = evaluate_inbetween(plan, order, time_of(order, plan.op_of(panel), 0.5));
  EXPECT_EQ(part_of(during, panel), nullptr);
  std::vector<double> heights;
  for (const char* name : {"bar_0", "bar_1", "bar_2"}) {
    const Part* bar = part_of(during, node_named(plan, name));
    ASSERT_NE(bar, nullptr) << name;
    EXPECT_TRUE(bar->is_curve());
    heights.push_back(bar->centre().z());
  }
  // The bars are distinct iso-lines of the panel, in order, heading for their own heights.
  EXPECT_LT(heights[0], heights[1]);
  EXPECT_LT(heights[1], heights[2]);
}

TEST(BlendOps, CutSplitStartsFromTheSourceCurvePieces) {
  const testing::BlendPair pair = testing::split_cut_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendNodeId left = node_named(plan, "bar_l"), right = node_named(plan, "bar_r");
  ASSERT_TRUE(left.is_valid() && right.is_valid());
  const BlendOrder order = default_blend_order(plan);
  const InBetween start = evaluate_inbetween(plan, order, time_of(order, plan.op_of(left), 1e-6));
  const Part* l = part_of(start, left);
  const Part* r = part_of(start, right);
  ASSERT_TRUE(l && r);
  const BSplineCurve& bar = pair.source.parts[pair.source.part_id("bar")].curve();
  // Piece 0 is the first half of the bar, piece 1 the second: together they are the bar.
  EXPECT_LT((l->point(0, 0) - bar.point(0.0)).norm(), 0.02);
  EXPECT_LT((l->point(1, 0) - bar.point(0.5)).norm(), 0.02);
  EXPECT_LT((r->point(0, 0) - bar.point(0.5)).norm(), 0.02);
  EXPECT_LT((r->point(1, 0) - bar.point(1.0)).norm(), 0.02);
}

TEST(BlendOps, MergePiecesMeetAndBecomeTheTargetPart) {
  const testing::BlendPair pair = testing::merge_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendNodeId low = node_named(plan, "low"), high = node_named(plan, "high"), middle = node_named(plan, "middle");
  EXPECT_EQ(plan.graph().nodes[middle].role, NodeRole::MergeTarget);
  EXPECT_EQ(plan.ops()[plan.op_of(low)].kind, BlendOpKind::Merge);
  const BlendOrder order = default_blend_order(plan);
  const double z_low0 = pair.source.parts[pair.source.part_id("low")].centre().z();
  const double z_high0 = pair.source.parts[pair.source.part_id("high")].centre().z();
  const InBetween mid = evaluate_inbetween(plan, order, time_of(order, plan.op_of(low), 0.5));
  const double gap0 = z_high0 - z_low0;
  const double gap = part_of(mid, high)->centre().z() - part_of(mid, low)->centre().z();
  EXPECT_NEAR(gap, 0.5 * gap0, 0.05 * gap0);
  const InBetween done = evaluate_inbetween(plan, order, time_of(order, plan.op_of(low), 1.0));
  EXPECT_EQ(part_of(done, low), nullptr);
  EXPECT_EQ(part_of(done, high), nullptr);
  ASSERT_NE(part_of(done, middle), nullptr);
}

TEST(BlendOps, TwoContactNullPartsGrowFromTheCentralJoint) {
  const testing::BlendPair pair = testing::rail_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendNodeId rail = node_named(plan, "rail");
  const NullSeed* seed = plan.seed_of(rail);
  ASSERT_NE(seed, nullptr);
  ASSERT_EQ(seed->kind, SeedKind::TwoHandles);
  // The structure path from one post's top to the other's runs down through the seat (or across the
  // bar joining them); its middle, the seed, lies on the part joining the posts.
  const auto [i, w] = seed->path.locate(0.5);
  const BlendNodeId middle = seed->path.points[w < 0.5 ? i : i + 1].node;
  const std::string name = plan.graph().nodes[middle].name;
  EXPECT_TRUE(name == "seat" || name == "bar_0") << name;
}

TEST(BlendOps, OnePointSeedsUseNaturalContinuation) {
  // An arm leaving a post at its end: the seed region is where the arm's tangent line meets the post.
  testing::GraphBuilder s("s"), t("t");
  for (auto* b : {&s, &t}) {
    b->add_sheet("seat", testing::flat_sheet({-0.3, -0.3, 0.4}, {0.6, 0, 0}, {0, 0.6, 0}));
    b->add_curve("post", testing::line_curve({0.0, 0.0, 0.4}, {0.0, 0.0, 1.0}));
    b->add_contact("seat", "post", {0.5, 0.5}, {0.0, 0.0});
  }
  t.add_curve("arm", testing::line_curve({0.0, 0.0, 0.8}, {0.3, 0.0, 0.8}));
  t.add_contact("post", "arm", {testing::line_curve({0.0, 0.0, 0.4}, {0.0, 0.0, 1.0}).closest_parameter({0, 0, 0.8}), 0.0},
                {0.0, 0.0});
  const StructureGraph src = s.build(), tgt = t.build();
  const BlendPlan plan(src, tgt, testing::match_by_name(src, tgt));
  const NullSeed* seed = plan.seed_of(node_named(plan, "arm"));
  ASSERT_NE(seed, nullptr);
  ASSERT_EQ(seed->kind, SeedKind::OnePoint);
  EXPECT_EQ(plan.graph().nodes[seed->seed].name, "post");
  EXPECT_NEAR(seed->self_at.u, 0.0, 1e-9);
  // The arm's tangent at u = 0 points back into the post at z = 0.8: the seed region is there.
  const Vec3 at = detail::point_at(plan.graph().nodes[seed->seed].pair->target, seed->seed_at);
  EXPECT_NEAR(at.z(), 0.8, 0.01);
}

TEST(BlendOps, SymmetricPartsRunTogetherAndOrdersArePermutationsOfSlots) {
  const testing::BlendPair pair = testing::grow_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendOpId legs = plan.op_of(node_named(plan, "leg_a"));
  for (const char* leg : {"leg_b", "leg_c", "leg_d"}) EXPECT_EQ(plan.op_of(node_named(plan, leg)), legs) << leg;
  const BlendOrder d = default_blend_order(plan);
  EXPECT_EQ(d.slots.size(), plan.ops().size());
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    BlendOrder r = random_blend_order(plan, seed);
    EXPECT_NO_THROW(check_order(plan, r));
    EXPECT_EQ(r.slots.size(), d.slots.size());
  }
  EXPECT_EQ(random_blend_order(plan, 9), random_blend_order(plan, 9));
  EXPECT_EQ(path_order(plan, 0, 123), d);
  EXPECT_EQ(path_order(plan, 1, 123), reversed_blend_order(plan));
}

}  // namespace
}  // namespace topomorph
