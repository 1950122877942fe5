// SPDX-License-Identifier: GPL-3.0-or-later
// Augmented graphs (thesis §4.4.4): node roles, names, edges, quasi edge correspondence.
#include "core/blend/augmented_graph.h"

#include <gtest/gtest.h>

#include <set>

#include "core/common/errors.h"
#include "tests/core/blend/blend_fixtures.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

std::size_t count_role(const AugmentedGraph& g, NodeRole r) {
  std::size_t n = 0;
  for (const AugmentedNode& node : g.nodes) n += node.role == r ? 1 : 0;
  return n;
}

TEST(AugmentedGraph, GivesEveryMatchKindItsNodesInOneNodeSet) {
  const testing::BlendPair grow = testing::grow_pair();
  const AugmentedGraph g = build_augmented_graph(grow.source, grow.target, grow.correspondence);
  EXPECT_EQ(count_role(g, NodeRole::Morph), 5u);
  EXPECT_EQ(count_role(g, NodeRole::Grow), 1u);
  const testing::BlendPair split = testing::split_clone_pair();
  const AugmentedGraph s = build_augmented_graph(split.source, split.target, split.correspondence);
  EXPECT_EQ(count_role(s, NodeRole::SplitSource), 1u);
  EXPECT_EQ(count_role(s, NodeRole::SplitPiece), 3u);
  ASSERT_EQ(s.families.size(), 1u);
  EXPECT_EQ(s.families[0].form, SplitForm::Clone);  // a file's 1 → m
  const testing::BlendPair merge = testing::merge_pair();
  const AugmentedGraph m = build_augmented_graph(merge.source, merge.target, merge.correspondence);
  EXPECT_EQ(count_role(m, NodeRole::MergePiece), 2u);
  EXPECT_EQ(count_role(m, NodeRole::MergeTarget), 1u);
  const testing::BlendPair cut = testing::split_cut_pair();
  const AugmentedGraph c = build_augmented_graph(cut.source, cut.target, cut.correspondence);
  ASSERT_EQ(c.families.size(), 1u);
  EXPECT_EQ(c.families[0].form, SplitForm::Cut);
  // target[k] = bar_r received piece 1 (the second half of the bar).
  for (BlendNodeId p : c.families[0].pieces) {
    const AugmentedNode& node = c.nodes[p];
    const bool right = cut.target.parts[node.target_part].name == "bar_r";
    EXPECT_EQ(node.piece, right ? 1 : 0);
    EXPECT_DOUBLE_EQ(node.pair->source_map.u0, right ? 0.5 : 0.0);
  }
}

TEST(AugmentedGraph, NamesNodesAfterTheirPartsUniquelyWithoutMagicSuffixes) {
  // Both graphs name their parts alike (as generated shapes do): target names that are taken get a
  // readable qualifier; the role lives in a field.
  const testing::BlendPair split = testing::split_clone_pair();
  const AugmentedGraph g = build_augmented_graph(split.source, split.target, split.correspondence);
  std::set<std::string> names;
  for (const AugmentedNode& n : g.nodes) {
    EXPECT_TRUE(names.insert(n.name).second) << n.name;
    EXPECT_EQ(n.name.find("_null"), std::string::npos);
    EXPECT_EQ(n.name.find('@'), std::string::npos);
  }
  EXPECT_TRUE(names.count("panel"));               // the split source keeps the source name
  EXPECT_TRUE(names.count("bar_0"));               // pieces are named after their target parts
  EXPECT_TRUE(names.count("seat (target)") == 0);  // seat is a Morph node, named once
}

TEST(AugmentedGraph, ConnectsPiecesWhereTheirTargetsTouchAndKeepsSharedEdgesOnce) {
  const testing::BlendPair split = testing::split_clone_pair();
  const AugmentedGraph g = build_augmented_graph(split.source, split.target, split.correspondence);
  const BlendNodeId post_l = g.node_of_source_part[split.source.part_id("post_l")];
  for (BlendNodeId piece : g.families[0].pieces) {
    bool shared = false;
    for (BlendEdgeId e : g.edges_of(piece))
      if (g.edges[e].other(piece) == post_l) {
        // The panel touched post_l in the source and every bar touches it in the target.
        EXPECT_EQ(g.edges[e].life, EdgeLife::Shared);
        EXPECT_TRUE(g.edges[e].in_both_inputs());
        shared = true;
      }
    EXPECT_TRUE(shared) << g.nodes[piece].name;
  }
  // Seat–post contacts exist in both inputs: one Shared edge each.
  std::size_t seat_post = 0;
  const BlendNodeId seat = g.node_of_source_part[split.source.part_id("seat")];
  for (BlendEdgeId e : g.edges_of(seat)) seat_post += g.edges[e].life == EdgeLife::Shared ? 1 : 0;
  EXPECT_EQ(seat_post, 2u);
}

TEST(AugmentedGraph, DecomposesManyToManyMatchesByProximity) {
  testing::GraphBuilder s("s"), t("t");
  s.add_curve("a", testing::line_curve({0, 0, 0}, {0, 0, 1}));
  s.add_curve("b", testing::line_curve({1, 0, 0}, {1, 0, 1}));
  t.add_curve("x", testing::line_curve({1.05, 0, 0}, {1.05, 0, 1}));
  t.add_curve("y", testing::line_curve({0.05, 0, 0}, {0.05, 0, 1}));
  t.add_curve("z", testing::line_curve({0.1, 0, 0}, {0.1, 0, 1}));
  const StructureGraph src = s.build(), tgt = t.build();
  Correspondence c;
  c.matches.push_back(testing::named_match(src, tgt, {"a", "b"}, {"x", "y", "z"}));
  const AugmentedGraph g = build_augmented_graph(src, tgt, c);
  // a ↔ y and b ↔ x by proximity; z joins its nearest source part a: a → {y, z} is a clone split.
  ASSERT_EQ(g.resolved.matches.size(), 2u);
  for (const PartMatch& m : g.resolved.matches) {
    if (m.source == std::vector<PartId>{src.part_id("a")}) {
      EXPECT_EQ(m.target.size(), 2u);
      EXPECT_EQ(m.split, SplitForm::Clone);
    } else {
      EXPECT_EQ(m.target, std::vector<PartId>{tgt.part_id("x")});
    }
  }
}

TEST(AugmentedGraph, PairsCrossingContactsOfAMorphNode) {
  // A bar on post p in the source and on post q in the target: a crossing contact of the bar.
  testing::GraphBuilder s("s"), t("t");
  for (auto* b : {&s, &t}) {
    b->add_sheet("base", testing::flat_sheet({-1, -0.5, 0}, {2, 0, 0}, {0, 1, 0}));
    b->add_curve("p", testing::line_curve({-0.5, 0, 0}, {-0.5, 0, 1}));
    b->add_curve("q", testing::line_curve({0.5, 0, 0}, {0.5, 0, 1}));
    b->add_contact("base", "p", {0.25, 0.5}, {0.0, 0.0});
    b->add_contact("base", "q", {0.75, 0.5}, {0.0, 0.0});
  }
  s.add_curve("bar", testing::line_curve({-0.5, 0, 1}, {-0.5, 0.3, 1}));
  s.add_contact("p", "bar", {1.0, 0.0}, {0.0, 0.0});
  t.add_curve("bar", testing::line_curve({0.5, 0, 1}, {0.5, 0.3, 1}));
  t.add_contact("q", "bar", {1.0, 0.0}, {0.0, 0.0});
  const StructureGraph src = s.build(), tgt = t.build();
  const AugmentedGraph g = build_augmented_graph(src, tgt, testing::match_by_name(src, tgt));
  ASSERT_EQ(g.crossings.size(), 1u);
  EXPECT_EQ(g.nodes[g.crossings[0].owner].name, "bar");
  EXPECT_EQ(g.edges[g.crossings[0].source_edge].life, EdgeLife::SourceOnly);
  EXPECT_EQ(g.edges[g.crossings[0].target_edge].life, EdgeLife::TargetOnly);
}

TEST(AugmentedGraph, RejectsCorrespondencesNamingMissingParts) {
  const testing::BlendPair p = testing::grow_pair();
  Correspondence bad = p.correspondence;
  bad.matches.push_back({{PartId(42)}, {PartId(0)}});
  EXPECT_THROW((void)build_augmented_graph(p.source, p.target, bad), NotFound);
  Correspondence bad_target = p.correspondence;
  bad_target.matches.push_back({{PartId(0)}, {PartId(17)}});
  EXPECT_THROW((void)build_augmented_graph(p.source, p.target, bad_target), NotFound);
  Correspondence empty_side = p.correspondence;
  empty_side.matches.push_back({{PartId(0)}, {}});
  EXPECT_THROW((void)build_augmented_graph(p.source, p.target, empty_side), InvalidInput);
}

}  // namespace
}  // namespace topomorph
