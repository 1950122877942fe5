// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the provenance GeoTopo reports per match (core/graph/correspondence.h): search, coverage
// and expansion matches, clone and cut splits with their pieces, and the alignment turn.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <set>

#include "core/geotopo/correspond.h"
#include "core/synthetic/collection.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::GraphBuilder;
using testing::line_curve;

/// A bar on two legs, and the same bar made of two halves meeting over the middle.
std::pair<StructureGraph, StructureGraph> long_bar_and_halves() {
  GraphBuilder a("long");
  a.add_curve("bar", line_curve({0, 0, 1}, {2, 0, 1}, 12));
  a.add_curve("leg_l", line_curve({0, 0, 0}, {0, 0, 1}));
  a.add_curve("leg_r", line_curve({2, 0, 0}, {2, 0, 1}));
  a.add_contact("bar", "leg_l", {0, 0}, {1, 0});
  a.add_contact("bar", "leg_r", {1, 0}, {1, 0});
  a.add_group({"leg_l", "leg_r"});
  GraphBuilder b("halves");
  b.add_curve("left", line_curve({0, 0, 1}, {1, 0, 1}));
  b.add_curve("right", line_curve({1, 0, 1}, {2, 0, 1}));
  b.add_curve("leg_l", line_curve({0, 0, 0}, {0, 0, 1}));
  b.add_curve("leg_r", line_curve({2, 0, 0}, {2, 0, 1}));
  b.add_contact("left", "leg_l", {0, 0}, {1, 0});
  b.add_contact("right", "leg_r", {1, 0}, {1, 0});
  b.add_contact("left", "right", {1, 0}, {0, 0});
  b.add_group({"leg_l", "leg_r"});
  b.add_group({"left", "right"});
  return {a.build(), b.build()};
}

const PartMatch* match_of(const Correspondence& c, PartId source) {
  for (const PartMatch& m : c.matches)
    if (std::find(m.source.begin(), m.source.end(), source) != m.source.end()) return &m;
  return nullptr;
}

TEST(MatchProvenance, ACurveCutIntoPiecesRecordsWhichPieceEachTargetGot) {
  const auto [whole, halves] = long_bar_and_halves();
  const GeoTopoResult r = correspond(whole, halves);
  const PartMatch* bar = match_of(r.correspondence, whole.part_id("bar"));
  ASSERT_NE(bar, nullptr);
  EXPECT_EQ(bar->origin, MatchOrigin::Search);
  ASSERT_EQ(bar->split, SplitForm::Cut);
  ASSERT_EQ(bar->target.size(), 2u);
  ASSERT_EQ(bar->pieces.size(), 2u);
  // Piece 0 starts at u = 0, at the left leg.
  for (std::size_t k = 0; k < 2; ++k)
    EXPECT_EQ(bar->pieces[k], halves.parts[bar->target[k]].name == "left" ? 0 : 1) << halves.parts[bar->target[k]].name;

  // The other way round the halves merge onto the bar: the pieces index the source side.
  const GeoTopoResult back = correspond(halves, whole);
  const auto it = std::find_if(back.correspondence.matches.begin(), back.correspondence.matches.end(),
                               [](const PartMatch& m) { return m.source.size() == 2; });
  ASSERT_NE(it, back.correspondence.matches.end());
  EXPECT_EQ(it->split, SplitForm::Cut);
  ASSERT_EQ(it->pieces.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(it->pieces[k], halves.parts[it->source[k]].name == "left" ? 0 : 1);
}

TEST(MatchProvenance, EveryBenchmarkMatchHasAConsistentOriginAndSplitForm) {
  // Beds (coverage completion onto head- and footboards) and velocipedes (spoke arrays expand).
  CollectionSpec spec;
  spec.categories = {Category::Bed, Category::Velocipede, Category::Chair};
  spec.count = 3;
  spec.seed = 7;
  const auto shapes = generate_collection(spec);
  std::set<MatchOrigin> origins;
  std::set<SplitForm> forms;
  for (std::size_t a = 0; a < shapes.size(); ++a)
    for (std::size_t b = a + 1; b < shapes.size(); ++b) {
      if (shapes[a].category != shapes[b].category) continue;
      const GeoTopoResult r = correspond(shapes[a].shape.graph, shapes[b].shape.graph);
      std::set<std::pair<PartId, PartId>> seen;
      for (const PartMatch& m : r.correspondence.matches) {
        origins.insert(m.origin);
        forms.insert(m.split);
        EXPECT_NE(m.origin, MatchOrigin::Given);
        if (m.split == SplitForm::Cut) {
          const auto& many = m.source.size() == 1 ? m.target : m.source;
          ASSERT_EQ(m.pieces.size(), many.size());
          std::vector<std::uint16_t> sorted = m.pieces;
          std::sort(sorted.begin(), sorted.end());
          for (std::size_t k = 0; k < sorted.size(); ++k) EXPECT_EQ(sorted[k], k);
        } else {
          EXPECT_TRUE(m.pieces.empty());
        }
        if (m.split != SplitForm::None) {
          EXPECT_TRUE(m.source.size() == 1 || m.target.size() == 1);
        }
        // Each (source, target) pair has one origin.
        for (PartId s : m.source)
          for (PartId t : m.target) EXPECT_TRUE(seen.insert({s, t}).second) << shapes[a].name << " " << shapes[b].name;
      }
    }
  EXPECT_TRUE(origins.contains(MatchOrigin::Search));
  EXPECT_TRUE(origins.contains(MatchOrigin::Coverage));
  EXPECT_TRUE(origins.contains(MatchOrigin::Expansion));
  EXPECT_TRUE(forms.contains(SplitForm::Clone));
}

TEST(MatchProvenance, TheTurnThatAlignsTheTargetIsReported) {
  const StructureGraph chair = testing::simple_chair();
  StructureGraph turned = chair;
  Affine3 half = Affine3::Identity();
  half.rotate(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitZ()));
  turned.transform(half);
  EXPECT_EQ(correspond(chair, chair).target_quarter_turns, 0);
  const GeoTopoResult r = correspond(chair, turned);
  EXPECT_TRUE(r.turned);
  EXPECT_EQ(r.target_quarter_turns, 2);
  EXPECT_EQ(correspond(turned, chair).target_quarter_turns, 2);
}

}  // namespace
}  // namespace topomorph
