// SPDX-License-Identifier: GPL-3.0-or-later
// Transitive correspondence: composition of part correspondences along bridge paths, and the rule.
#include "core/collection/transitive_correspondence.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "core/collection/collection_distance.h"
#include "core/collection/uncovered_share.h"
#include "core/common/errors.h"
#include "core/evaluation/precision_recall.h"
#include "core/geotopo/correspond.h"
#include "core/synthetic/collection.h"

namespace topomorph {
namespace {

std::vector<PartPair> pairs(std::initializer_list<std::pair<int, int>> items) {
  std::vector<PartPair> out;
  for (auto [s, t] : items) out.emplace_back(PartId(s), PartId(t));
  return out;
}

PartLabels labels(std::initializer_list<const char*> names) {
  PartLabels out;
  for (const char* n : names) out.push_back(n);
  return out;
}

// A store of correspondences for unordered pairs, read in either direction.
struct PairStore {
  std::map<std::pair<std::size_t, std::size_t>, std::vector<PartPair>> stored;  // key (i, j), i < j
  std::size_t lookups = 0;
  std::vector<PartPair> operator()(std::size_t from, std::size_t to) {
    ++lookups;
    if (from < to) return stored.at({from, to});
    std::vector<PartPair> out;
    for (const auto& [a, b] : stored.at({to, from})) out.emplace_back(b, a);
    return out;
  }
};

TEST(ComposeCorrespondences, FollowsOneToManyMatchesThroughTheMiddleShape) {
  // Thesis §3.6.1: a ↔ b1, a ↔ b2, c ↔ b1 ⇒ a ↔ c. Here a = part 0, b1, b2 = parts 0, 1 of the middle.
  EXPECT_EQ(compose_correspondences(pairs({{0, 0}, {0, 1}}), pairs({{0, 5}})), pairs({{0, 5}}));
  EXPECT_EQ(compose_correspondences(pairs({{0, 0}, {1, 0}, {2, 1}}), pairs({{0, 3}, {0, 4}, {1, 4}, {2, 9}})),
            pairs({{0, 3}, {0, 4}, {1, 3}, {1, 4}, {2, 4}}));
  EXPECT_TRUE(compose_correspondences(pairs({{0, 0}}), pairs({{1, 1}})).empty());
}

// Shapes 0 and 2 are chairs whose direct correspondence failed (seat and back swapped, legs on the
// back); shape 1 is a bridge matched well to both; shape 3 is far from everything.
struct BridgeCase {
  DistanceMatrix d{4};
  PairStore store;
  PartLabels chair_a = labels({"seat", "back", "leg.front", "leg.back"});
  PartLabels bridge = labels({"leg.back", "leg.front", "back", "seat"});
  PartLabels chair_c = labels({"back", "seat", "leg.back", "leg.front"});
  BridgeCase() {
    d.set_symmetric(0, 1, 0.1);
    d.set_symmetric(1, 2, 0.2);
    d.set_symmetric(0, 2, 0.9);
    d.set_symmetric(0, 3, 1.0);
    d.set_symmetric(1, 3, 1.0);
    d.set_symmetric(2, 3, 1.0);
    store.stored[{0, 1}] = pairs({{0, 3}, {1, 2}, {2, 1}, {3, 0}});
    store.stored[{1, 2}] = pairs({{0, 2}, {1, 3}, {2, 0}, {3, 1}});
    store.stored[{0, 2}] = pairs({{0, 0}, {1, 1}, {2, 0}, {3, 0}});  // wrong everywhere
    store.stored[{0, 3}] = store.stored[{1, 3}] = store.stored[{2, 3}] = {};
  }
};

TEST(TransitiveCorrespondence, ABridgeRepairsAPairThatFailsDirectly) {
  BridgeCase c;
  const BridgeGraph graph(c.d);
  const TransitiveCorrespondence t = transitive_correspondence(c.d, graph, 0, 2, std::ref(c.store));
  EXPECT_EQ(t.bridge.shapes, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_NEAR(t.bridge.cost, 0.3, 1e-12);
  EXPECT_TRUE(t.is_transitive);
  EXPECT_EQ(&t.chosen(), &t.composed);
  const PairEvaluation direct = evaluate_pair(t.direct, c.chair_a, c.chair_c);
  const PairEvaluation composed = evaluate_pair(t.composed, c.chair_a, c.chair_c);
  EXPECT_EQ(direct.fine.precision, 0.0);
  EXPECT_EQ(composed.fine.precision, 1.0);
  EXPECT_EQ(composed.fine.recall, 1.0);
  EXPECT_EQ(c.store.lookups, 3u);  // direct pair and two hops
}

TEST(TransitiveCorrespondence, KeepsTheDirectCorrespondenceUnderTheRule) {
  BridgeCase c;
  const BridgeGraph graph(c.d);
  // A good direct pair: the bridge costs more than the direct edge.
  const TransitiveCorrespondence good = transitive_correspondence(c.d, graph, 0, 1, std::ref(c.store));
  EXPECT_FALSE(good.is_transitive);
  EXPECT_EQ(good.chosen(), good.direct);
  // Only pairs at least `poor_distance` apart are considered, and the path must beat ratio × direct.
  EXPECT_FALSE(transitive_correspondence(c.d, graph, 0, 2, std::ref(c.store), {.poor_distance = 0.95}).is_transitive);
  EXPECT_FALSE(transitive_correspondence(c.d, graph, 0, 2, std::ref(c.store), {.path_ratio = 0.3}).is_transitive);
  EXPECT_TRUE(transitive_correspondence(c.d, graph, 0, 2, std::ref(c.store), {.path_ratio = 0.34}).is_transitive);
  EXPECT_THROW((void)transitive_correspondence(c.d, graph, 0, 2, std::ref(c.store), {.path_ratio = -1.0}), InvalidInput);
  EXPECT_THROW((void)transitive_correspondence(DistanceMatrix(3), graph, 0, 2, std::ref(c.store)), InvalidInput);
}

TEST(TransitiveCorrespondence, RuleAndCompositionWorkOnAKnownBridge) {
  BridgeCase c;
  const BridgePath bridge{{0, 1, 2}, 0.3};
  EXPECT_TRUE(chooses_bridge(0.9, bridge));
  EXPECT_FALSE(chooses_bridge(0.2, bridge));
  EXPECT_TRUE(chooses_bridge(std::numeric_limits<double>::quiet_NaN(), bridge));
  EXPECT_FALSE(chooses_bridge(0.9, BridgePath{}));
  EXPECT_FALSE(chooses_bridge(0.9, bridge, {.poor_distance = 1.0}));
  EXPECT_THROW((void)chooses_bridge(0.9, bridge, {.poor_distance = -1.0}), InvalidInput);
  EXPECT_EQ(compose_along(bridge, std::ref(c.store)), pairs({{0, 1}, {1, 0}, {2, 3}, {3, 2}}));
  EXPECT_EQ(c.store.lookups, 2u);
  EXPECT_TRUE(compose_along(BridgePath{}, std::ref(c.store)).empty());
}

TEST(TransitiveCorrespondence, AMissingDirectPairTakesTheBridge) {
  BridgeCase c;
  c.d.set_symmetric(0, 2, std::numeric_limits<double>::quiet_NaN());
  const TransitiveCorrespondence t = transitive_correspondence(c.d, BridgeGraph(c.d), 0, 2, std::ref(c.store));
  EXPECT_TRUE(t.is_transitive);
  EXPECT_TRUE(t.direct.empty());
  EXPECT_EQ(c.store.lookups, 2u);
}

TEST(TransitiveCorrespondence, GeoTopoPairRepairedThroughABridgeShape) {
  // Three airplanes of the default benchmark (seed 2026): GeoTopo's direct correspondence of
  // airplane_000 and airplane_006 is poor (fine precision 0.25), while both correspond well with
  // airplane_001, and the path through it has the lower summed covered distance. (The chairs this
  // test used before, 008 → 011 → 014, no longer need the bridge: the group-box turn pre-test gets
  // their direct pair right.)
  const ShapeOptions o;
  std::vector<GeneratedShape> shapes;
  for (std::size_t index : {0, 1, 6})
    shapes.push_back(generate_shape(Category::Airplane, o, shape_seed(2026, Category::Airplane, index)));
  DistanceMatrix d(3);
  PairStore store;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i + 1; j < 3; ++j) {
      const GeoTopoResult r = correspond(shapes[i].graph, shapes[j].graph, {.keep_deformed = false});
      store.stored[{i, j}] = r.correspondence.pairs();
      const UncoveredShares u =
          uncovered_shares(structure_samples(shapes[i].graph), structure_samples(shapes[j].graph), r.correspondence.pairs());
      d.set_symmetric(i, j, collection_distance({r.energy, r.energy_forward, r.energy_backward, u.source, u.target}));
    }
  const TransitiveCorrespondence t = transitive_correspondence(d, BridgeGraph(d), 0, 2, std::ref(store));
  EXPECT_EQ(t.bridge.shapes, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_TRUE(t.is_transitive);
  const PairEvaluation direct = evaluate_pair(t.direct, shapes[0].labels, shapes[2].labels);
  const PairEvaluation composed = evaluate_pair(t.composed, shapes[0].labels, shapes[2].labels);
  EXPECT_LT(direct.fine.precision, 0.5);
  EXPECT_GT(composed.fine.precision, 0.9);
  EXPECT_GT(composed.fine.recall, direct.fine.recall);
}

}  // namespace
}  // namespace topomorph
