// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/geotopo/correspond.h: identity, invariances, determinism, bad input, the authors'
// chair pair, a big pair, threads.
#include "core/geotopo/correspond.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <thread>

#include "core/common/errors.h"
#include "core/synthetic/generators.h"
#include "storage/correspondence_txt.h"
#include "storage/shape_io.h"
#include "tests/support/graph_builders.h"
#include "tests/support/shared_data.h"

namespace topomorph {
namespace {

using testing::flat_sheet;
using testing::GraphBuilder;
using testing::line_curve;

std::vector<std::pair<PartId, PartId>> identity_pairs(const StructureGraph& g) {
  std::vector<std::pair<PartId, PartId>> out;
  for (PartId p : g.parts.ids()) out.emplace_back(p, p);
  return out;
}

// Every part of the searched source is matched: the input source when the forward search won, the
// input target when the backward one did (its unreached source parts stay unmatched, thesis §3.4.3).
void expect_complete_and_finite(const GeoTopoResult& r, const StructureGraph& source, const StructureGraph& target) {
  EXPECT_TRUE(std::isfinite(r.energy));
  EXPECT_TRUE(std::isfinite(r.energy_forward));
  EXPECT_TRUE(std::isfinite(r.energy_backward));
  EXPECT_TRUE(std::isfinite(r.terms.deformation) && std::isfinite(r.terms.connectivity) && std::isfinite(r.terms.split));
  EXPECT_GE(r.energy, 0.0);
  EXPECT_LE(r.energy, 1.0);
  EXPECT_DOUBLE_EQ(r.energy, r.reversed ? r.energy_backward : r.energy_forward) << "the energy is the returned search's";
  std::set<PartId> seen_source, seen_target;
  for (const auto& [s, t] : r.correspondence.pairs()) {
    seen_source.insert(s);
    seen_target.insert(t);
  }
  if (r.reversed) {
    EXPECT_TRUE(r.unmatched_target.empty());
    EXPECT_EQ(seen_target.size(), target.part_count());
  } else {
    EXPECT_TRUE(r.unmatched_source.empty());
    EXPECT_EQ(seen_source.size(), source.part_count());
  }
  for (const Part& p : r.deformed.parts)
    for (const Vec3& c : p.controls()) ASSERT_TRUE(c.allFinite());
}

StructureGraph transformed(StructureGraph g, const Affine3& map) {
  g.transform(map);
  return g;
}

Affine3 turn(double angle, const Vec3& shift = Vec3::Zero(), double scale = 1.0) {
  Affine3 a = Affine3::Identity();
  a.translate(shift);
  a.scale(scale);
  a.rotate(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
  return a;
}

class Identity : public ::testing::TestWithParam<int> {};

TEST_P(Identity, ShapeAgainstItsCopyHasZeroEnergyAndTheIdentity) {
  const StructureGraph g = GetParam() == 0 ? testing::simple_chair() : testing::simple_table();
  const Affine3 maps[] = {Affine3::Identity(), turn(0, {3.0, -2.0, 0.5}), turn(0, {0.1, 0.2, 0}, 2.5),
                          turn(std::numbers::pi, {1.0, 1.0, 0.0}), turn(std::numbers::pi, {0, 0, 0}, 0.3)};
  for (std::size_t i = 0; i < std::size(maps); ++i) {
    const GeoTopoResult r = correspond(g, transformed(g, maps[i]));
    EXPECT_NEAR(r.energy, 0.0, 1e-9);
    expect_complete_and_finite(r, g, g);
    const bool turned = i >= 3;
    if (GetParam() == 1 && turned) {
      // The table is itself symmetric under a 180° turn: its turned copy is geometrically the same
      // shape, so the part it lands on is as good an answer as the part it came from. Demand a
      // bijection at zero energy.
      std::set<PartId> s_seen, t_seen;
      for (const auto& [s, t] : r.correspondence.pairs()) {
        s_seen.insert(s);
        t_seen.insert(t);
      }
      EXPECT_EQ(r.correspondence.pairs().size(), g.part_count());
      EXPECT_EQ(s_seen.size(), g.part_count());
      EXPECT_EQ(t_seen.size(), g.part_count());
    } else {
      EXPECT_EQ(r.correspondence.pairs(), identity_pairs(g)) << "map " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, Identity, ::testing::Values(0, 1));

TEST(Correspond, ChairToTableMatchesEveryPartAndStoresBothDirections) {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  const GeoTopoResult r = correspond(chair, table);
  expect_complete_and_finite(r, chair, table);
  EXPECT_EQ(r.trace.runs.size(), 4u);
  EXPECT_GT(r.trace.energy_evaluations, 0u);
  // Legs onto legs.
  const auto pairs = r.correspondence.pairs();
  for (const char* leg : {"leg_fl", "leg_fr", "leg_br", "leg_bl"}) {
    bool onto_leg = false;
    for (const auto& [s, t] : pairs)
      if (s == chair.part_id(leg) && table.parts[t].name.starts_with("leg")) onto_leg = true;
    EXPECT_TRUE(onto_leg) << leg;
  }
  const GeoTopoResult back = correspond(table, chair);
  EXPECT_NEAR(back.energy_forward, r.energy_backward, 1e-12);
  EXPECT_NEAR(back.energy_backward, r.energy_forward, 1e-12);
}

TEST(Correspond, IsDeterministicAndThreadSafe) {
  const GeoTopoOptions options;
  const PreparedShape chair(testing::simple_chair(), options), table(testing::simple_table(), options);
  const GeoTopoResult first = correspond(chair, table, options);
  for (int threads : {1, 2, 4}) {
    std::vector<GeoTopoResult> results(static_cast<std::size_t>(threads));
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i)
      pool.emplace_back([&, i] { results[static_cast<std::size_t>(i)] = correspond(chair, table, options); });
    for (auto& t : pool) t.join();
    for (const auto& r : results) {
      EXPECT_EQ(r.correspondence, first.correspondence);
      EXPECT_EQ(r.energy, first.energy);
      EXPECT_EQ(r.trace.runs, first.trace.runs);
      EXPECT_EQ(r.deformed, first.deformed);
    }
  }
}

TEST(Correspond, IncrementalAndFullEnergySearchesAgree) {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  const GeoTopoResult inc = correspond(chair, table);
  const GeoTopoResult full = correspond(chair, table, {.incremental_energy = false});
  EXPECT_NEAR(inc.energy, full.energy, 1e-9);
  EXPECT_EQ(inc.correspondence, full.correspondence);
}

TEST(Correspond, OptionsAreHonoured) {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  const GeoTopoResult one = correspond(chair, table, {.both_directions = false, .alignment = {.try_turn = false}});
  EXPECT_EQ(one.trace.runs.size(), 1u);
  EXPECT_FALSE(one.reversed);
  const GeoTopoResult thesis = correspond(chair, table, {.energy_form = EnergyForm::Thesis});
  EXPECT_TRUE(std::isfinite(thesis.energy));
  const GeoTopoResult hull = correspond(chair, table, {.solidity = SolidityForm::ConvexHull});
  expect_complete_and_finite(hull, chair, table);
  const GeoTopoResult nosym = correspond(chair, table, {.use_symmetry = false});
  expect_complete_and_finite(nosym, chair, table);
  const GeoTopoResult coarse = correspond(chair, table, {.both_directions = false, .coarse_part_count = 2});
  EXPECT_FALSE(coarse.correspondence.matches.empty());
  EXPECT_LT(coarse.correspondence.pairs().size(), chair.part_count() * 4);
  const GeoTopoResult narrow = correspond(chair, table, {.search = {.local_width = 1, .global_width = 1}});
  expect_complete_and_finite(narrow, chair, table);
}

TEST(Correspond, FallsBackWhenEveryCandidateFailsAGate) {
  // Gates so tight that nothing passes: the search must still match every part, and say so.
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  const GeoTopoResult r = correspond(chair, table, {.search = {.centre_gate = 1e-9, .increment_gate = -1.0}});
  expect_complete_and_finite(r, chair, table);
  EXPECT_GT(r.trace.fallback_levels, 0u);
}

// ---- bad input ---------------------------------------------------------------------------------

StructureGraph flat_graph() {
  // Exactly planar: every control at z = 0 (zero height), straight parts, zero box extents.
  GraphBuilder b("flat");
  b.add_sheet("plate", flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
  b.add_curve("rail", line_curve({0, 0, 0}, {1, 0, 0}));
  b.add_curve("rail2", line_curve({0, 1, 0}, {1, 1, 0}));
  b.add_contact("plate", "rail", {0.5, 0.0}, {0.5, 0});
  b.add_contact("plate", "rail2", {0.5, 1.0}, {0.5, 0});
  b.add_group({"rail", "rail2"});
  return b.build();
}

StructureGraph degenerate_graph() {
  // A zero-length curve (all controls equal) and a collapsed sheet touching it.
  GraphBuilder b("degenerate");
  b.add_curve("dot", BSplineCurve(std::vector<Vec3>(6, Vec3(0.2, 0.2, 0.5))));
  b.add_sheet("line_sheet", flat_sheet({0, 0, 0}, {1, 0, 1}, {0, 0, 0}));
  b.add_curve("post", line_curve({0, 0, 0}, {0, 0, 1}));
  b.add_contact("dot", "line_sheet", {0.5, 0}, {0.5, 0.5});
  b.add_contact("post", "line_sheet", {0.0, 0}, {0.0, 0.0});
  return b.build();
}

StructureGraph no_contacts_graph() {
  GraphBuilder b("loose");
  b.add_curve("a", line_curve({0, 0, 0}, {0, 0, 1}));
  b.add_curve("b", line_curve({1, 0, 0}, {1, 0, 1}));
  b.add_sheet("c", flat_sheet({0, 0, 1}, {1, 0, 0}, {0, 1, 0}));
  b.add_group({"a", "b"});
  return b.build();
}

StructureGraph point_graph() {
  GraphBuilder b("point");
  b.add_curve("p", BSplineCurve(std::vector<Vec3>(4, Vec3(1, 2, 3))));
  b.add_curve("q", BSplineCurve(std::vector<Vec3>(4, Vec3(1, 2, 3))));
  b.add_contact("p", "q", {0.5, 0}, {0.5, 0});
  return b.build();
}

StructureGraph two_components() {
  GraphBuilder b("components");
  b.add_sheet("top", flat_sheet({0, 0, 1}, {1, 0, 0}, {0, 1, 0}));
  b.add_curve("leg", line_curve({0.5, 0.5, 0}, {0.5, 0.5, 1}));
  b.add_contact("top", "leg", {0.5, 0.5}, {1, 0});
  b.add_sheet("top2", flat_sheet({2, 0, 1}, {1, 0, 0}, {0, 1, 0}));
  b.add_curve("leg2", line_curve({2.5, 0.5, 0}, {2.5, 0.5, 1}));
  b.add_contact("top2", "leg2", {0.5, 0.5}, {1, 0});
  return b.build();
}

TEST(CorrespondBadInput, EveryOddShapeGivesAFiniteCompleteResult) {
  const std::vector<StructureGraph> odd = {testing::single_part_graph(),
                                           testing::disconnected_graph(),
                                           flat_graph(),
                                           degenerate_graph(),
                                           no_contacts_graph(),
                                           point_graph(),
                                           two_components()};
  const std::vector<StructureGraph> partners = {testing::simple_chair(), testing::single_part_graph(), flat_graph(),
                                                point_graph()};
  for (const StructureGraph& a : odd)
    for (const StructureGraph& b : partners) {
      SCOPED_TRACE(a.name + " vs " + b.name);
      const GeoTopoResult r = correspond(a, b);
      expect_complete_and_finite(r, a, b);
      const GeoTopoResult back = correspond(b, a);
      expect_complete_and_finite(back, b, a);
    }
  for (const StructureGraph& a : odd) {
    SCOPED_TRACE(a.name + " vs itself");
    const GeoTopoResult r = correspond(a, a);
    expect_complete_and_finite(r, a, a);
    EXPECT_NEAR(r.energy, 0.0, 1e-9);
  }
}

TEST(CorrespondBadInput, EmptyOrBrokenGraphsAreInvalidInput) {
  StructureGraph empty;
  empty.name = "empty";
  EXPECT_THROW((void)correspond(empty, testing::simple_chair()), InvalidInput);
  EXPECT_THROW((void)correspond(testing::simple_chair(), empty), InvalidInput);
  StructureGraph nan = testing::simple_chair();
  nan.parts[PartId(0u)].controls()[0] = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW((void)correspond(nan, testing::simple_chair()), InvalidInput);
  StructureGraph dangling = testing::simple_chair();
  dangling.contacts[ContactId(0u)].b = PartId(99u);
  EXPECT_THROW((void)correspond(dangling, testing::simple_chair()), InvalidInput);
  EXPECT_THROW((void)correspond(testing::simple_chair(), testing::simple_chair(), {.samples_per_direction = 1}), InvalidInput);
}

// ---- a big pair ----------------------------------------------------------------------------------

// A fence: `posts` posts (one translation group) and rails between neighbours (rails grouped in
// translation groups of 10), about 2 · posts parts.
StructureGraph fence(std::size_t posts, double lean) {
  GraphBuilder b("fence" + std::to_string(posts));
  for (std::size_t i = 0; i < posts; ++i) {
    const double x = static_cast<double>(i) * 0.1;
    b.add_curve("post" + std::to_string(i), line_curve({x, 0, 0}, {x + lean, 0, 1}));
  }
  std::vector<std::string> group;
  for (std::size_t i = 0; i + 1 < posts; ++i) {
    const double x = static_cast<double>(i) * 0.1;
    const std::string name = "rail" + std::to_string(i);
    b.add_curve(name, line_curve({x + 0.5 * lean, 0, 0.5}, {x + 0.1 + 0.5 * lean, 0, 0.5}));
    b.add_contact(name, "post" + std::to_string(i), {0, 0}, {0.5, 0});
    b.add_contact(name, "post" + std::to_string(i + 1), {1, 0}, {0.5, 0});
    group.push_back(name);
    if (group.size() == 10) {
      b.add_group(group);
      group.clear();
    }
  }
  if (group.size() >= 2) b.add_group(group);
  std::vector<std::string> all_posts;
  for (std::size_t i = 0; i < posts; ++i) all_posts.push_back("post" + std::to_string(i));
  for (std::size_t i = 0; i < posts; i += 10) {
    std::vector<std::string> ten(all_posts.begin() + static_cast<std::ptrdiff_t>(i),
                                 all_posts.begin() + static_cast<std::ptrdiff_t>(std::min(posts, i + 10)));
    if (ten.size() >= 2) b.add_group(ten);
  }
  return b.build();
}

TEST(Correspond, TwoHundredPartPairCompletes) {
  const StructureGraph a = fence(100, 0.0), b = fence(101, 0.05);
  ASSERT_GE(a.part_count(), 199u);
  const GeoTopoResult r = correspond(a, b, {.both_directions = false, .alignment = {.try_turn = false}});
  expect_complete_and_finite(r, a, b);
  const std::size_t groups = 20;  // ≈ levels; K = max(20, target groups)
  EXPECT_LE(r.trace.energy_evaluations, (groups + 1) * 21 * 2 * 22 + 100);
}

// ---- the authors' chair pair -----------------------------------------------------------------

TEST(Correspond, AuthorsChairPairMatchesTheirCorrespondenceExactly) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const StructureGraph source = storage::read_shape(dir / "Source" / "SimpleChair1.xml");
  const StructureGraph target = storage::read_shape(dir / "Target" / "shortChair01.xml");
  const Correspondence truth = resolve_names(storage::read_correspondence_txt(dir / "correspondence.txt"), source, target);
  const GeoTopoResult r = correspond(source, target);
  const auto got = r.correspondence.pairs(), want = truth.pairs();
  std::size_t hit = 0;
  for (const auto& p : got) hit += std::count(want.begin(), want.end(), p);
  const double precision = got.empty() ? 0.0 : static_cast<double>(hit) / static_cast<double>(got.size());
  const double recall = static_cast<double>(hit) / static_cast<double>(want.size());
  std::string text;
  for (const auto& [s, t] : got) text += source.parts[s].name + "->" + target.parts[t].name + " ";
  EXPECT_DOUBLE_EQ(precision, 1.0) << text << " energy " << r.energy << " reversed " << r.reversed;
  EXPECT_DOUBLE_EQ(recall, 1.0) << text;
  EXPECT_TRUE(r.reversed) << "the authors get it through the reverse direction";
  EXPECT_TRUE(std::isfinite(r.energy));
}

// ---- the turn trial: a tall end goes to the tall end ---------------------------------------------

GeneratedShape first_bed_with(const std::string& board_a, const std::string& board_b) {
  for (std::uint64_t seed = 1; seed < 500; ++seed) {
    GeneratedShape bed = generate_bed(ShapeOptions{.random_turns = false}, seed);
    auto has = [&](const std::string& l) { return std::find(bed.labels.begin(), bed.labels.end(), l) != bed.labels.end(); };
    if (has(board_a) && has(board_b)) return bed;
  }
  ADD_FAILURE() << "no bed with " << board_a << " and " << board_b;
  return {};
}

// A bed with a headboard panel and a barred footboard against a bed with a barred headboard and a
// footboard panel, turned 180° about z: the bars weigh most in a sample-cloud distance (which then
// prefers bars on bars, head to foot), but the silhouette puts the tall headboard on the tall
// headboard, so every head part (headboard, head legs) maps to a head part.
TEST(Correspond, TurnedBedsMapHeadToHeadWhateverTheBoardsAreMadeOf) {
  const GeneratedShape a = first_bed_with("headboard.panel", "footboard.bar");
  GeneratedShape b = first_bed_with("headboard.bar", "footboard.panel");
  Affine3 turn = Affine3::Identity();
  turn.rotate(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitZ()));
  b.graph.transform(turn);
  auto head = [](const std::string& l) { return l.starts_with("headboard") || l.starts_with("leg.head"); };
  auto foot = [](const std::string& l) { return l.starts_with("footboard") || l.starts_with("leg.foot"); };
  for (TurnTest test : {TurnTest::ProfileThenChamfer, TurnTest::HeightProfile}) {
    const GeoTopoResult r = correspond(a.graph, b.graph, GeoTopoOptions{.alignment = {.turn_test = test}});
    EXPECT_TRUE(r.turned) << "test " << static_cast<int>(test);
    for (const auto& [s, t] : r.correspondence.pairs()) {
      EXPECT_FALSE(head(a.labels[s]) && foot(b.labels[t]))
          << a.labels[s] << " -> " << b.labels[t] << " (test " << static_cast<int>(test) << ")";
      EXPECT_FALSE(foot(a.labels[s]) && head(b.labels[t]))
          << a.labels[s] << " -> " << b.labels[t] << " (test " << static_cast<int>(test) << ")";
    }
  }
}

TEST(GeoTopoDirection, SummedRuleReturnsTheRunWithTheLowestSummedEnergy) {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  const GeoTopoResult r = correspond(chair, table);
  ASSERT_FALSE(r.trace.runs.empty());
  const SearchRun& won = r.trace.runs[r.trace.winner];
  for (const SearchRun& run : r.trace.runs) EXPECT_LE(won.terms.summed, run.terms.summed + 1e-12);
  EXPECT_DOUBLE_EQ(r.energy, won.energy);
  EXPECT_EQ(r.reversed, won.reversed);
}

TEST(GeoTopoDirection, LowerEnergyRuleReturnsTheMinimumEnergy) {
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  const GeoTopoResult r = correspond(chair, table, GeoTopoOptions{.direction_rule = DirectionRule::LowerEnergy});
  for (const SearchRun& run : r.trace.runs) EXPECT_LE(r.energy, run.energy + 1e-12);
  EXPECT_DOUBLE_EQ(r.energy, std::min(r.energy_forward, r.energy_backward));
}

TEST(GeoTopoDirection, BothRulesAgreeBothWaysRound) {
  // (a, b) and (b, a) run the same four searches with roles swapped: the same energy and the
  // same pairs, mirrored.
  const StructureGraph chair = testing::simple_chair(), table = testing::simple_table();
  for (const DirectionRule rule : {DirectionRule::SummedEnergy, DirectionRule::LowerEnergy}) {
    const GeoTopoOptions o{.direction_rule = rule};
    const GeoTopoResult ab = correspond(chair, table, o), ba = correspond(table, chair, o);
    EXPECT_DOUBLE_EQ(ab.energy, ba.energy);
    EXPECT_NE(ab.reversed, ba.reversed);
    std::vector<std::pair<PartId, PartId>> mirrored;
    for (const auto& [s, t] : ba.correspondence.pairs()) mirrored.emplace_back(t, s);
    std::sort(mirrored.begin(), mirrored.end());
    EXPECT_EQ(ab.correspondence.pairs(), mirrored);
  }
}

// A swivel base: a seat on a post over `feet` curves fanning out across the post's axis.
StructureGraph swivel_stool(int feet, double reach) {
  GraphBuilder b("swivel_" + std::to_string(feet));
  b.add_sheet("seat", flat_sheet({-0.25, -0.25, 0.5}, {0.5, 0, 0}, {0, 0.5, 0}));
  b.add_curve("post", line_curve({0, 0, 0.05}, {0, 0, 0.5}));
  b.add_contact("seat", "post", {0.5, 0.5}, {1.0, 0});
  std::vector<std::string> names;
  for (int k = 0; k < feet; ++k) {
    const double a = 2 * std::numbers::pi * k / feet + 0.3;
    const std::string name = "foot" + std::to_string(k);
    b.add_curve(name, line_curve({0, 0, 0.05}, {reach * std::cos(a), reach * std::sin(a), 0.0}));
    b.add_contact("post", name, {0.0, 0}, {0.0, 0});
    names.push_back(name);
  }
  b.add_group(names);
  return b.build();
}

TEST(GeoTopoExpansion, SwivelFeetPairAsAWholeTableLegsDoNot) {
  const StructureGraph four = swivel_stool(4, 0.3), three = swivel_stool(3, 0.35);
  const GeoTopoResult r = correspond(four, three);
  std::set<std::pair<std::string, std::string>> feet_pairs;
  for (const auto& [s, t] : r.correspondence.pairs())
    if (four.parts[s].name.starts_with("foot") && three.parts[t].name.starts_with("foot"))
      feet_pairs.emplace(four.parts[s].name, three.parts[t].name);
  EXPECT_EQ(feet_pairs.size(), 12u) << "every foot of one base pairs with every foot of the other";

  const GeoTopoResult plain = correspond(four, three, GeoTopoOptions{.reporting = {.expand_repeated_groups = false}});
  std::size_t plain_feet = 0;
  for (const auto& [s, t] : plain.correspondence.pairs())
    plain_feet += four.parts[s].name.starts_with("foot") && three.parts[t].name.starts_with("foot") ? 1 : 0;
  EXPECT_LT(plain_feet, 12u);

  // Four table legs run along the rotation axis: each keeps its own corner.
  const StructureGraph table = testing::simple_table();
  EXPECT_EQ(correspond(table, table).correspondence.pairs(), identity_pairs(table));
}

TEST(GeoTopoSplits, ASheetSplitsOntoCurvesOnlyWhenTheyAreAnArrayOrNothingElseFits) {
  // A source of one sheet (a board) against a target of two far-apart legs (a reflection pair)
  // and a sheet: the board goes to the sheet, not split onto the legs.
  GraphBuilder src("board");
  src.add_sheet("base", flat_sheet({-0.5, -1, 0.3}, {1, 0, 0}, {0, 2, 0}));
  src.add_sheet("board", flat_sheet({-0.5, -1, 0.3}, {1, 0, 0}, {0, 0, 0.3}));
  src.add_contact("base", "board", {0.5, 0.0}, {0.5, 0.0});
  GraphBuilder tgt("legs");
  tgt.add_sheet("base", flat_sheet({-0.5, -1, 0.3}, {1, 0, 0}, {0, 2, 0}));
  tgt.add_curve("leg.left", line_curve({0.45, -0.95, 0.0}, {0.45, -0.95, 0.3}));
  tgt.add_curve("leg.right", line_curve({-0.45, -0.95, 0.0}, {-0.45, -0.95, 0.3}));
  tgt.add_contact("base", "leg.left", {0.95, 0.03}, {1.0, 0});
  tgt.add_contact("base", "leg.right", {0.05, 0.03}, {1.0, 0});
  tgt.add_group({"leg.left", "leg.right"});
  const StructureGraph s = src.build(), t = tgt.build();
  const auto board_targets = [&](const GeoTopoResult& r) {
    std::set<std::string> out;
    for (const auto& [a, b] : r.correspondence.pairs())
      if (s.parts[a].name == "board") out.insert(t.parts[b].name);
    return out;
  };
  GeoTopoOptions o{.both_directions = false, .reporting = {.cover_distance = 0.0}};
  const GeoTopoResult plausible = correspond(s, t, o);
  EXPECT_EQ(board_targets(plausible), std::set<std::string>{"base"});
  o.splits.sheet_splits_onto_arrays_only = false;
  const GeoTopoResult any = correspond(s, t, o);
  EXPECT_EQ(board_targets(any), (std::set<std::string>{"leg.left", "leg.right"})) << "the code would split it onto the legs";

  // With nothing but the two legs to go to, the sheet still splits onto them (every source part
  // ends matched).
  GraphBuilder only_legs("only_legs");
  only_legs.add_curve("leg.left", line_curve({0.45, 0, 0.0}, {0.45, 0, 0.3}));
  only_legs.add_curve("leg.right", line_curve({-0.45, 0, 0.0}, {-0.45, 0, 0.3}));
  only_legs.add_curve("bar", line_curve({-0.45, 0, 0.3}, {0.45, 0, 0.3}));
  only_legs.add_contact("bar", "leg.left", {1.0, 0}, {1.0, 0});
  only_legs.add_contact("bar", "leg.right", {0.0, 0}, {1.0, 0});
  only_legs.add_group({"leg.left", "leg.right"});
  GraphBuilder lone("lone_sheet");
  lone.add_sheet("board", flat_sheet({-0.5, 0, 0.0}, {1, 0, 0}, {0, 0, 0.3}));
  const StructureGraph l = lone.build(), ol = only_legs.build();
  const GeoTopoResult r = correspond(l, ol, GeoTopoOptions{.both_directions = false});
  EXPECT_TRUE(r.unmatched_source.empty());
  EXPECT_TRUE(std::isfinite(r.energy));
}

}  // namespace
}  // namespace topomorph
