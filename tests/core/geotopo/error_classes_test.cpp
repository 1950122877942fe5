// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 15 error classes 2-4 on constructed shapes (tests/support/geotopo_pairs.h): a pair that
// the matcher got wrong before each fix, with the option that fixes it on and off.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/evaluation/precision_recall.h"
#include "core/geotopo/correspond.h"
#include "core/geotopo/cover_unmatched.h"
#include "core/synthetic/collection.h"
#include "tests/support/geotopo_pairs.h"

namespace topomorph {
namespace {

using testing::AirplaneTail;
using testing::constructed_airplane;
using testing::constructed_velocipede;
using testing::inset_leg_table;
using testing::tall_end_bicycle;

using NamePairs = std::set<std::pair<std::string, std::string>>;

NamePairs name_pairs(const GeoTopoResult& r, const StructureGraph& s, const StructureGraph& t) {
  NamePairs out;
  for (const auto& [x, y] : r.correspondence.pairs()) out.emplace(s.parts[x].name, t.parts[y].name);
  return out;
}

std::string listing(const NamePairs& pairs) {
  std::string text;
  for (const auto& [a, b] : pairs) text += a + "->" + b + " ";
  return text;
}

bool has(const NamePairs& pairs, const std::string& a, const std::string& b) { return pairs.contains({a, b}); }

// Class 2: two tables whose halves differ only in where the legs stand, by less than a millimetre
// (b's legs 0.8 mm and 0.1 mm from a's): the turn pre-test cannot tell front from back, so both
// turns are searched, and the turned fit comes out 0.7 % lower in energy by the sub-millimetre
// differences alone. Neither table is turned: front ↔ front is the answer.
TEST(TurnMargin, AnAmbiguousTurnKeepsTheUprightAnswerUnlessTheEnergyIsClearlyLower) {
  const StructureGraph a = inset_leg_table(0.05, 0.051), b = inset_leg_table(0.0508, 0.0501);
  const GeoTopoResult before = correspond(a, b);  // the default: the lower energy decides
  ASSERT_EQ(before.trace.runs.size(), 4u) << "the pre-test must leave the turn ambiguous";
  EXPECT_TRUE(before.turned) << "without the margin the turned fit wins (else this test shows nothing)";
  GeoTopoOptions margin;
  margin.alignment.turn_energy_margin = 0.1;
  const GeoTopoResult r = correspond(a, b, margin);
  EXPECT_FALSE(r.turned);
  const NamePairs p = name_pairs(r, a, b);
  for (const char* leg : {"leg.front.left", "leg.front.right", "leg.back.left", "leg.back.right"})
    EXPECT_TRUE(has(p, leg, leg)) << leg << ": " << listing(p);
}

TEST(TurnMargin, AClearlyBetterTurnStillWins) {
  // Legs 28 cm apart between the ends: the pre-test (or the energy) still turns the target.
  const StructureGraph a = inset_leg_table(0.02, 0.3), b = inset_leg_table(0.3, 0.02);
  GeoTopoOptions margin;
  margin.alignment.turn_energy_margin = 0.1;
  const GeoTopoResult r = correspond(a, b, margin);
  EXPECT_TRUE(r.turned) << listing(name_pairs(r, a, b));
}

// Class 3: a single part against a left / right pair maps onto both members. Reflection completion
// reads what the search left unmatched; these are the two ways a search leaves it.
TEST(ReflectionCompletion, AnUnmatchedFinMapsOntoBothFinsOfAVTail) {
  const StructureGraph three = constructed_airplane(AirplaneTail::FinAndStabilizers);
  const StructureGraph vee = constructed_airplane(AirplaneTail::VTail);
  const ShapeSamples s(vee), t(three);
  const PartId fin = three.part_id("tail.fin");
  // Coverage alone leaves the fin out (it lies on neither fin of the V); the fold puts it on both.
  EXPECT_TRUE(cover_unmatched_targets(s, t, std::vector<PartId>{fin}, 0.05).empty());
  const auto pairs = cover_unmatched_by_reflection(s, t, std::vector<PartId>{fin}, 0.05);
  EXPECT_EQ(pairs,
            (std::vector<std::pair<PartId, PartId>>{{vee.part_id("tail.fin.left"), fin}, {vee.part_id("tail.fin.right"), fin}}));
}

TEST(ReflectionCompletion, AFlatPairIsNeverFoldedOntoTheFuselage) {
  // Stabilizers fold into a line along the fuselage: no evidence of a split, so never matched so.
  const StructureGraph three = constructed_airplane(AirplaneTail::FinAndStabilizers),
                       fin = constructed_airplane(AirplaneTail::Fin);
  const std::vector<PartId> stabilizers{three.part_id("tail.stabilizer.left"), three.part_id("tail.stabilizer.right")};
  EXPECT_TRUE(cover_unmatched_by_reflection(ShapeSamples(fin), ShapeSamples(three), stabilizers, 0.05).empty());
  // Velocipedes have no clear global mirror plane (their cranks are point-symmetric), so their
  // rear wheels are outside this completion (a known limit: the search's own split must do).
  const StructureGraph bike = constructed_velocipede(false), trike = constructed_velocipede(true);
  const ShapeSamples s(bike), t(trike);
  EXPECT_LT(s.mirror_axis(), 0);
  const std::vector<PartId> rims{trike.part_id("wheel.rear.left.rim"), trike.part_id("wheel.rear.right.rim")};
  EXPECT_TRUE(cover_unmatched_by_reflection(s, t, rims, 0.2).empty());
}

TEST(ReflectionCompletion, CorrespondMatchesTheSinglePartOntoThePairBothWays) {
  const StructureGraph three = constructed_airplane(AirplaneTail::FinAndStabilizers),
                       vee = constructed_airplane(AirplaneTail::VTail);
  for (const auto& [s, t] : {std::pair{&three, &vee}, std::pair{&vee, &three}}) {
    const NamePairs p = name_pairs(correspond(*s, *t), *s, *t);
    for (const char* side : {"tail.fin.left", "tail.fin.right"})
      EXPECT_TRUE(s == &three ? has(p, "tail.fin", side) : has(p, side, "tail.fin")) << listing(p);
    for (const auto& [a, b] : p) EXPECT_FALSE(a.starts_with("tail.stabilizer") && b == "fuselage") << listing(p);
    for (const auto& [a, b] : p) EXPECT_FALSE(b.starts_with("tail.stabilizer") && a == "fuselage") << listing(p);
  }
}

// Class 4 (traced, not a defect of the code): a T-tail's stabilizers sit on the fin's top, a low
// tail's on the fuselage — a full box height apart, beyond the code's centre gate (0.5 in the
// normalised box), so no search may pair them and they go to the pair at their height, the wings.
TEST(ErrorTrace, TTailStabilizersLieBeyondTheCentreGateOfLowOnes) {
  const StructureGraph high = constructed_airplane(AirplaneTail::TTail),
                       low = constructed_airplane(AirplaneTail::FinAndStabilizers);
  const ShapeSamples a(high), b(low);
  const auto centre = [](const ShapeSamples& s, const StructureGraph& g) {
    return s.groups()[s.group_of(g.part_id("tail.stabilizer.left"))].normalized_centre;
  };
  EXPECT_GT((centre(a, high) - centre(b, low)).norm(), GeoTopoOptions{}.search.centre_gate);
  const NamePairs p = name_pairs(correspond(high, low), high, low);
  EXPECT_FALSE(has(p, "tail.stabilizer.left", "tail.stabilizer.left")) << listing(p);
  EXPECT_TRUE(has(p, "wing.main.left", "tail.stabilizer.left")) << listing(p);
}

// Class 4, velocipedes: a bicycle's chain stays have no counterpart on a tricycle; the search must
// place them, and puts both on a crank (a curve leaving the seat tube's foot, as they do); the rear
// hub they hold then follows their far ends onto the pedal. The wrong pedal ↔ rear wheel pair is
// the connectivity term keeping a forced match's contacts.
TEST(ErrorTrace, AForcedChainStayMatchDragsTheRearHubOntoAPedal) {
  const StructureGraph bike = constructed_velocipede(false), trike = constructed_velocipede(true);
  const NamePairs p = name_pairs(correspond(bike, trike), bike, trike);
  EXPECT_TRUE(has(p, "frame.stay.chain.left", "crank.right") && has(p, "frame.stay.chain.right", "crank.right")) << listing(p);
  EXPECT_TRUE(has(p, "wheel.rear.hub", "pedal.right")) << listing(p);
}

// Velocipede turns (issue 15, velocipede precision). Two tricycles of the tuning seed 7
// (velocipede_002 and velocipede_000 of its collection), neither turned: the silhouette test reads
// the top only, and with a tall part at each end (saddle, handlebar) it clearly prefers the turn,
// so ProfileThenChamfer searches the turned alignment alone and matches rear wheels to the front
// one (fine precision 0.05). The sample clouds lean upright; TurnTest::Consensus sees the two tests
// disagree, searches both alignments, and the energy keeps the upright one.
TEST(TurnConsensus, DisagreeingTestsLeaveTheTurnToTheEnergy) {
  const ShapeOptions shape = CollectionSpec{}.shape;
  const GeneratedShape a = generate_shape(Category::Velocipede, shape, shape_seed(7, Category::Velocipede, 2));
  const GeneratedShape b = generate_shape(Category::Velocipede, shape, shape_seed(7, Category::Velocipede, 0));
  ASSERT_EQ(a.turned, b.turned) << "neither or both turned: the upright alignment is the truth";
  GeoTopoOptions profile_first;
  profile_first.alignment.turn_test = TurnTest::ProfileThenChamfer;
  const GeoTopoResult before = correspond(a.graph, b.graph, profile_first);
  EXPECT_TRUE(before.turned) << "the silhouette verdict turns the target (else this test shows nothing)";
  EXPECT_EQ(before.trace.runs.size(), 2u) << "one alignment searched";
  GeoTopoOptions consensus;
  consensus.alignment.turn_test = TurnTest::Consensus;
  const GeoTopoResult r = correspond(a.graph, b.graph, consensus);
  EXPECT_EQ(r.trace.runs.size(), 4u) << "the tests disagree: both alignments searched";
  EXPECT_FALSE(r.turned);
  const PairEvaluation e = evaluate_pair(r.correspondence.pairs(), a.labels, b.labels);
  const PairEvaluation e0 = evaluate_pair(before.correspondence.pairs(), a.labels, b.labels);
  EXPECT_GT(e.fine.precision, e0.fine.precision + 0.5) << e0.fine.precision << " -> " << e.fine.precision;
}

// Velocipede turns by group boxes (issue 15, velocipede precision): two bicycles, neither turned,
// one with a tall saddle and one with a tall handlebar. The silhouette reads the tallest end and
// clearly prefers the turn (ProfileThenChamfer searches it alone and matches the front wheel to the
// rear one); the boxes of the search groups (wheels, fork and chain-stay pairs, tubes) line up
// upright, so GroupBoxesFirst, the default, searches the upright alignment alone.
TEST(TurnGroupBoxes, TallPartsAtOppositeEndsDoNotTurnTheTarget) {
  const StructureGraph a = tall_end_bicycle(false), b = tall_end_bicycle(true);
  GeoTopoOptions profile_first;
  profile_first.alignment.turn_test = TurnTest::ProfileThenChamfer;
  const GeoTopoResult before = correspond(a, b, profile_first);
  ASSERT_TRUE(before.turned) << "the silhouette turns the target (else this test shows nothing)";
  const NamePairs p0 = name_pairs(before, a, b);
  EXPECT_FALSE(has(p0, "wheel.front.rim", "wheel.front.rim")) << listing(p0);
  const GeoTopoResult r = correspond(a, b);
  EXPECT_FALSE(r.turned);
  EXPECT_EQ(r.trace.runs.size(), 2u) << "a clear group-box verdict: one alignment searched";
  const NamePairs p = name_pairs(r, a, b);
  for (const char* part : {"wheel.front.rim", "wheel.rear.rim", "fork.left", "frame.stay.chain.left"})
    EXPECT_TRUE(has(p, part, part)) << part << ": " << listing(p);
}

// The same pair with the tall-handlebar bicycle turned: the group boxes clearly prefer the turn.
TEST(TurnGroupBoxes, TurnsATurnedCopy) {
  const StructureGraph a = tall_end_bicycle(false);
  StructureGraph b = tall_end_bicycle(true);
  Affine3 turn = Affine3::Identity();
  turn.rotate(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitZ()));
  b.transform(turn);
  const GeoTopoResult r = correspond(a, b);
  EXPECT_TRUE(r.turned);
  EXPECT_EQ(r.trace.runs.size(), 2u);
  const NamePairs p = name_pairs(r, a, b);
  for (const char* part : {"wheel.front.rim", "wheel.rear.rim", "fork.left"})
    EXPECT_TRUE(has(p, part, part)) << part << ": " << listing(p);
}

TEST(TurnConsensus, AgreeingTestsStillTurnATurnedCopy) {
  const StructureGraph a = constructed_velocipede(false);
  StructureGraph b = constructed_velocipede(false);
  Affine3 turn = Affine3::Identity();
  turn.rotate(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitZ()));
  b.transform(turn);
  GeoTopoOptions consensus;
  consensus.alignment.turn_test = TurnTest::Consensus;
  const GeoTopoResult r = correspond(a, b, consensus);
  EXPECT_TRUE(r.turned);
  EXPECT_EQ(r.trace.runs.size(), 2u) << "a clear verdict both tests share: one alignment searched";
  const NamePairs p = name_pairs(r, a, b);
  for (const char* part : {"wheel.front.rim", "handlebar.bar", "seat.saddle", "wheel.rear.rim"})
    EXPECT_TRUE(has(p, part, part)) << part << ": " << listing(p);
}

// Class 4, airplanes: a flat left / right pair folded onto a narrow part on the mirror plane.
TEST(FlatPairFolds, AStabilizerPairOntoAFinIsAFoldAndLikePartsAreNot) {
  const StructureGraph low = constructed_airplane(AirplaneTail::FinAndStabilizers),
                       high = constructed_airplane(AirplaneTail::TTail), vee = constructed_airplane(AirplaneTail::VTail);
  const ShapeSamples a(low), b(high), v(vee);
  const auto id = [](const StructureGraph& g, const char* name) { return g.part_id(name); };
  const std::vector<std::pair<PartId, PartId>> pairs{
      {id(low, "tail.stabilizer.left"), id(high, "tail.fin")},              // flat pair onto the fin: a fold
      {id(low, "tail.stabilizer.right"), id(high, "fuselage")},             // onto the fuselage: a fold
      {id(low, "tail.fin"), id(high, "tail.stabilizer.left")},              // the other way round: a fold
      {id(low, "tail.stabilizer.left"), id(high, "tail.stabilizer.left")},  // pair onto pair
      {id(low, "wing.main.right"), id(high, "wing.main.right")},
      {id(low, "tail.fin"), id(high, "tail.fin")},
      {id(low, "fuselage"), id(high, "fuselage")}};
  std::vector<std::pair<PartId, PartId>> expected(pairs.begin(), pairs.begin() + 3);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(flat_pair_folds(a, b, pairs), expected);
  // A V-tail's fins reach along the plane as far as across it: no flat pair, no fold onto a fin.
  const std::vector<std::pair<PartId, PartId>> fins{{id(vee, "tail.fin.left"), id(low, "tail.fin")},
                                                    {id(vee, "tail.fin.right"), id(low, "tail.fin")}};
  EXPECT_TRUE(flat_pair_folds(v, a, fins).empty());
  // Velocipedes have no clear mirror plane: nothing is a fold.
  const StructureGraph bike = constructed_velocipede(false);
  const ShapeSamples c(bike);
  const std::vector<std::pair<PartId, PartId>> wheels{{id(bike, "pedal.left"), id(bike, "frame.tube.seat")}};
  EXPECT_TRUE(flat_pair_folds(c, c, wheels).empty());
}

// The tuning seed 7's airplane_001 (stabilizers on the fin's top) against airplane_007 (a low
// tail): the centre gate keeps the backward search from pairing the two stabilizer pairs, so it
// merges airplane_007's stabilizers onto airplane_001's fin (fine precision 0.80). Dropping the
// fold leaves only right pairs.
TEST(FlatPairFolds, CorrespondDropsAStabilizerPairMergedOntoAFin) {
  const ShapeOptions shape = CollectionSpec{}.shape;
  const GeneratedShape a = generate_shape(Category::Airplane, shape, shape_seed(7, Category::Airplane, 1));
  const GeneratedShape b = generate_shape(Category::Airplane, shape, shape_seed(7, Category::Airplane, 7));
  GeoTopoOptions keep;
  keep.reporting.drop_flat_pair_folds = false;
  // The generator's part names are opaque: read the pairs by label.
  const auto label_pairs = [&](const GeoTopoResult& g) {
    NamePairs out;
    for (const auto& [x, y] : g.correspondence.pairs()) out.emplace(a.labels[x], b.labels[y]);
    return out;
  };
  const GeoTopoResult before = correspond(a.graph, b.graph, keep);
  const NamePairs p0 = label_pairs(before);
  ASSERT_TRUE(has(p0, "tail.fin", "tail.stabilizer.left")) << "the fold is reported without the rule: " << listing(p0);
  const GeoTopoResult r = correspond(a.graph, b.graph);
  const NamePairs p = label_pairs(r);
  for (const auto& [x, y] : p) EXPECT_FALSE(x == "tail.fin" && y.starts_with("tail.stabilizer")) << listing(p);
  EXPECT_TRUE(has(p, "tail.fin", "tail.fin")) << listing(p);
  const PairEvaluation e0 = evaluate_pair(before.correspondence.pairs(), a.labels, b.labels);
  const PairEvaluation e = evaluate_pair(r.correspondence.pairs(), a.labels, b.labels);
  EXPECT_GT(e.fine.precision, e0.fine.precision);
  EXPECT_DOUBLE_EQ(e.fine.recall, e0.fine.recall);
}

// Velocipede precision, the size gate (issue 15): the tuning seed 7's velocipede_001 against
// velocipede_006. Ed reads rod directions only, so bending velocipede_001's short left crank onto
// velocipede_006's long seat tube costs less than crank ↔ crank; the size gate keeps curves off
// curves of less than 0.4 (or more than 2.5) times their size relative to the shape. On by
// default (0.4) together with the array guard: alone, on held-out seeds it also moves a table
// stretcher with no counterpart from a pedestal onto an array of feet (ArrayGuard below).
TEST(SizeGate, ACrankIsNotBentOntoTheSeatTube) {
  const ShapeOptions shape = CollectionSpec{}.shape;
  const GeneratedShape a = generate_shape(Category::Velocipede, shape, shape_seed(7, Category::Velocipede, 1));
  const GeneratedShape b = generate_shape(Category::Velocipede, shape, shape_seed(7, Category::Velocipede, 6));
  const auto label_pairs = [&](const GeoTopoResult& g) {
    NamePairs out;
    for (const auto& [x, y] : g.correspondence.pairs()) out.emplace(a.labels[x], b.labels[y]);
    return out;
  };
  const auto onto_seat_tube = [](const NamePairs& p) {
    return std::any_of(p.begin(), p.end(),
                       [](const auto& xy) { return xy.first.starts_with("crank.") && xy.second == "frame.tube.seat"; });
  };
  GeoTopoOptions off;
  off.search.size_gate = 0.0;
  const GeoTopoResult before = correspond(a.graph, b.graph, off);
  const NamePairs p0 = label_pairs(before);
  ASSERT_TRUE(onto_seat_tube(p0)) << "without the gate a crank takes the seat tube: " << listing(p0);
  GeoTopoOptions gated;
  gated.search.size_gate = 0.4;
  const GeoTopoResult r = correspond(a.graph, b.graph, gated);
  const NamePairs p = label_pairs(r);
  EXPECT_FALSE(onto_seat_tube(p)) << listing(p);
  EXPECT_TRUE(has(p, "frame.tube.seat", "frame.tube.seat")) << listing(p);
  const PairEvaluation e0 = evaluate_pair(before.correspondence.pairs(), a.labels, b.labels);
  const PairEvaluation e = evaluate_pair(r.correspondence.pairs(), a.labels, b.labels);
  EXPECT_GE(e.fine.precision, e0.fine.precision);
  EXPECT_GE(e.fine.recall, e0.fine.recall);
}

// The array guard (issue 15): seed 23's table_001 has a lone stretcher that table_005 (a pedestal
// on four feet) has no counterpart for. With the size gate the search clones it onto the feet
// array, and the report read one pair per foot: four wrong pairs for one misplaced part. With the
// guard the stretcher keeps at most the foot nearest it (none when that foot lies far from it).
TEST(ArrayGuard, ALoneStretcherClonedOntoTheFeetIsNotReportedOncePerFoot) {
  const ShapeOptions shape = CollectionSpec{}.shape;
  const GeneratedShape a = generate_shape(Category::Table, shape, shape_seed(23, Category::Table, 1));
  const GeneratedShape b = generate_shape(Category::Table, shape, shape_seed(23, Category::Table, 5));
  const auto stretcher_feet = [&](const GeoTopoResult& g) {
    std::size_t n = 0;
    for (const auto& [x, y] : g.correspondence.pairs()) n += a.labels[x] == "stretcher" && b.labels[y] == "leg.foot";
    return n;
  };
  GeoTopoOptions off;
  off.search.size_gate = 0.4;
  off.reporting.lone_part_array_reach = 0.0;
  const GeoTopoResult before = correspond(a.graph, b.graph, off);
  ASSERT_GE(stretcher_feet(before), 3u) << "without the guard the stretcher is reported against every foot";
  GeoTopoOptions guarded = off;
  guarded.reporting.lone_part_array_reach = GeoTopoOptions{}.reporting.lone_part_array_reach;
  ASSERT_GT(guarded.reporting.lone_part_array_reach, 0.0) << "the guard is on by default";
  const GeoTopoResult r = correspond(a.graph, b.graph, guarded);
  EXPECT_LE(stretcher_feet(r), 1u);
  const PairEvaluation e0 = evaluate_pair(before.correspondence.pairs(), a.labels, b.labels);
  const PairEvaluation e = evaluate_pair(r.correspondence.pairs(), a.labels, b.labels);
  EXPECT_GT(e.fine.precision, e0.fine.precision);
  EXPECT_GE(e.fine.recall, e0.fine.recall);
}

}  // namespace
}  // namespace topomorph
