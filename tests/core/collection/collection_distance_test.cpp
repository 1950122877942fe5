// SPDX-License-Identifier: GPL-3.0-or-later
// Structure samples, uncovered shares and the collection distances, on built and generated shapes.
#include "core/collection/collection_distance.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/collection/uncovered_share.h"
#include "core/common/errors.h"
#include "core/geotopo/correspond.h"
#include "core/synthetic/collection.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

std::vector<PartPair> pairs(std::initializer_list<std::pair<int, int>> items) {
  std::vector<PartPair> out;
  for (auto [s, t] : items) out.emplace_back(PartId(s), PartId(t));
  return out;
}

IdVector<PartId, double> samples(std::initializer_list<double> values) {
  IdVector<PartId, double> out;
  for (double v : values) out.push_back(v);
  return out;
}

TEST(StructureSamples, CountsLengthAndAreaOnTheUnitHeightShape) {
  // simple_table: a 1.2 × 0.8 top at 0.75 m and four 0.75 m legs; unit height scales by 1 / 0.75.
  const StructureGraph table = testing::simple_table();
  const IdVector<PartId, double> s = structure_samples(table, 0.1);
  const double scale = 1.0 / table.height();
  EXPECT_NEAR(s[table.part_id("top")], 1.2 * 0.8 * scale * scale / 0.01, 1e-6);
  EXPECT_NEAR(s[table.part_id("leg_a")], table.parts[table.part_id("leg_a")].extent() * scale / 0.1, 1e-9);
  EXPECT_EQ(structure_samples(table, 100.0)[table.part_id("leg_a")], 1.0);  // at least one sample per part
  EXPECT_THROW((void)structure_samples(table, 0.0), InvalidInput);
}

TEST(UncoveredShares, BalancedCoverageChargesSizeMismatch) {
  // Source: seat 10, back 10, legs 5 + 5. Target: base 90, headboard 10, legs 2 + 2 (bed-like).
  const auto source = samples({10, 10, 5, 5});
  const auto target = samples({90, 10, 2, 2});
  const std::vector<PartPair> c = pairs({{0, 0}, {1, 1}, {2, 2}, {3, 3}});
  const UncoveredShares balanced = uncovered_shares(source, target, c);
  // Covered per match: 10, 10, 2, 2 = 24 of 30 source and of 104 target samples.
  EXPECT_DOUBLE_EQ(balanced.source, 1.0 - 24.0 / 30.0);
  EXPECT_DOUBLE_EQ(balanced.target, 1.0 - 24.0 / 104.0);
  EXPECT_EQ(uncovered_shares(source, target, c, CoverageRule::UnmatchedParts), (UncoveredShares{0.0, 0.0}));
  EXPECT_EQ(uncovered_shares(source, source, c), (UncoveredShares{0.0, 0.0}));
}

TEST(UncoveredShares, JoinsMatchesThatShareAPart) {
  // Two legs (5 + 5) onto one post (10), and one leg also onto a foot (4): one group of 10 vs 14.
  const auto source = samples({5, 5, 20});
  const auto target = samples({10, 4, 30});
  const std::vector<PartPair> c = pairs({{0, 0}, {1, 0}, {1, 1}});
  const UncoveredShares u = uncovered_shares(source, target, c);
  EXPECT_DOUBLE_EQ(u.source, 1.0 - 10.0 / 30.0);
  EXPECT_DOUBLE_EQ(u.target, 1.0 - 10.0 / 44.0);
  const UncoveredShares parts = uncovered_shares(source, target, c, CoverageRule::UnmatchedParts);
  EXPECT_DOUBLE_EQ(parts.source, 20.0 / 30.0);
  EXPECT_DOUBLE_EQ(parts.target, 30.0 / 44.0);
  EXPECT_THAT(
      [&] {
        (void)uncovered_shares(source, target, pairs({{0, 3}}));
      },
      ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("(0, 3)")));
  EXPECT_EQ(uncovered_shares({}, {}, {}), (UncoveredShares{0.0, 0.0}));
}

TEST(CollectionDistance, KindsNamesAndBadWeights) {
  const PairDistanceInputs in{
      .energy = 0.01, .energy_forward = 0.01, .energy_backward = 0.3, .uncovered_source = 0.0, .uncovered_target = 0.4};
  EXPECT_DOUBLE_EQ(collection_distance(in, {.kind = CollectionDistance::Energy}), 0.01);
  EXPECT_DOUBLE_EQ(collection_distance(in, {.kind = CollectionDistance::MeanEnergy}), 0.155);
  EXPECT_DOUBLE_EQ(collection_distance(in), 0.155 + 0.5 * 0.2);
  EXPECT_DOUBLE_EQ(collection_distance(in, {.uncovered_weight = 0.0}), 0.155);
  EXPECT_TRUE(std::isnan(collection_distance(PairDistanceInputs{})));
  EXPECT_THROW((void)collection_distance(in, {.uncovered_weight = -1.0}), InvalidInput);
  for (CollectionDistance k : {CollectionDistance::Energy, CollectionDistance::MeanEnergy, CollectionDistance::Covered})
    EXPECT_EQ(parse_collection_distance(to_string(k)), k);
  EXPECT_FALSE(parse_collection_distance("nearest").has_value());
}

PairDistanceInputs inputs_of(const StructureGraph& a, const StructureGraph& b) {
  const GeoTopoResult r = correspond(a, b, {.keep_deformed = false});
  const std::vector<PartPair> p = r.correspondence.pairs();
  const UncoveredShares u = uncovered_shares(structure_samples(a), structure_samples(b), p);
  return {r.energy, r.energy_forward, r.energy_backward, u.source, u.target};
}

TEST(CollectionDistance, CoveredDistanceRanksATableNearATableNotAChair) {
  // The example on the default benchmark (seed 2026): by the thesis' distance table_000's
  // nearest shape is chair_001 (the table is matched into the chair, leaving its back free).
  const ShapeOptions o;
  const StructureGraph table_000 = generate_shape(Category::Table, o, shape_seed(2026, Category::Table, 0)).graph;
  const StructureGraph table_010 = generate_shape(Category::Table, o, shape_seed(2026, Category::Table, 10)).graph;
  const StructureGraph chair_001 = generate_shape(Category::Chair, o, shape_seed(2026, Category::Chair, 1)).graph;
  const PairDistanceInputs to_chair = inputs_of(table_000, chair_001), to_table = inputs_of(table_000, table_010);
  const CollectionDistanceOptions thesis{.kind = CollectionDistance::Energy};
  EXPECT_LT(collection_distance(to_chair, thesis), collection_distance(to_table, thesis));
  EXPECT_GT(to_chair.uncovered_target, 0.2);  // the chair's back (and posts) stay uncovered
  EXPECT_LT(collection_distance(to_table), collection_distance(to_chair));
}

}  // namespace
}  // namespace topomorph
