// SPDX-License-Identifier: GPL-3.0-or-later
// The baseline matcher (core/baseline): identity, invariance to pose and scale, degenerate inputs,
// the real chair pair against the authors' correspondence.txt.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "core/baseline/correspond_baseline.h"
#include "core/baseline/hausdorff.h"
#include "core/baseline/vertical_reflection.h"
#include "core/common/errors.h"
#include "core/evaluation/precision_recall.h"
#include "core/synthetic/generators.h"
#include "storage/correspondence_txt.h"
#include "storage/shape_io.h"
#include "tests/support/graph_builders.h"
#include "tests/support/shared_data.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

std::vector<PartPair> identity_pairs(const StructureGraph& g) {
  std::vector<PartPair> out;
  for (PartId p : g.parts.ids()) out.emplace_back(p, p);
  return out;
}

PartLabels unique_labels(const StructureGraph& g) {
  PartLabels labels;
  for (const Part& p : g.parts) labels.push_back(p.name);
  return labels;
}

TEST(Hausdorff, KnownDistances) {
  const std::vector<Vec3> a{{0, 0, 0}, {1, 0, 0}}, b{{0, 0, 0}, {3, 0, 0}};
  EXPECT_DOUBLE_EQ(directed_hausdorff(a, b), 1.0);
  EXPECT_DOUBLE_EQ(directed_hausdorff(b, a), 2.0);
  EXPECT_DOUBLE_EQ(hausdorff(a, b), 2.0);
  EXPECT_DOUBLE_EQ(hausdorff(a, a), 0.0);
  EXPECT_DOUBLE_EQ(hausdorff(std::vector<Vec3>{}, std::vector<Vec3>{}), 0.0);
  EXPECT_TRUE(std::isinf(hausdorff(a, std::vector<Vec3>{})));
}

TEST(Hausdorff, EarlyBreakIsExact) {
  // Compare with the plain double loop on a scattered set.
  std::vector<Vec3> a, b;
  for (int i = 0; i < 60; ++i) {
    a.emplace_back(std::sin(i * 1.3), std::cos(i * 0.7), 0.1 * i);
    b.emplace_back(std::cos(i * 2.1), std::sin(i * 0.4), 0.05 * i * std::sin(i));
  }
  double brute = 0.0;
  for (const Vec3& p : a) {
    double m = 1e300;
    for (const Vec3& q : b) m = std::min(m, (p - q).norm());
    brute = std::max(brute, m);
  }
  EXPECT_DOUBLE_EQ(directed_hausdorff(a, b), brute);
}

TEST(VerticalReflection, FindsATurnedMirrorPlane) {
  // A set mirrored in the vertical plane whose normal is at 30° from +x.
  const double angle = std::numbers::pi / 6;
  const Vec3 n(std::cos(angle), std::sin(angle), 0.0);
  std::vector<Vec3> points;
  for (int i = 0; i < 12; ++i) {
    const Vec3 p(0.3 + 0.05 * i, 0.02 * i * i - 0.4, 0.1 * i);
    points.push_back(p);
    points.push_back(reflect(p, Vec3::Zero(), n));
  }
  const auto r = detect_vertical_reflection(points);
  EXPECT_TRUE(r.is_symmetric);
  EXPECT_NEAR(r.angle, angle, 1e-3);
  EXPECT_LT(r.relative_deviation, 1e-3);
}

TEST(VerticalReflection, SquareTablePrefersNoTurnAndLopsidedSetIsNotSymmetric) {
  const StructureGraph table = simple_table();
  std::vector<Vec3> points;
  for (const Part& p : table.parts)
    for (const Vec3& q : p.sample(6)) points.push_back(q);
  const auto r = detect_vertical_reflection(points);
  EXPECT_TRUE(r.is_symmetric);
  EXPECT_NEAR(std::min(r.angle, std::numbers::pi - r.angle), 0.0, 1e-6);
  const std::vector<Vec3> lopsided{{0, 0, 0}, {1, 0, 0}, {1, 0.2, 0}, {0.1, 0.9, 0.5}, {0.7, 0.3, 1.0}};
  EXPECT_FALSE(detect_vertical_reflection(lopsided).is_symmetric);
  EXPECT_TRUE(detect_vertical_reflection(std::vector<Vec3>{}).is_symmetric);
}

TEST(Baseline, ShapeAgainstItselfGivesTheIdentity) {
  for (const StructureGraph& g : {simple_chair(), simple_table()}) {
    const BaselineResult r = correspond_baseline(g, g);
    EXPECT_EQ(r.correspondence.pairs(), identity_pairs(g)) << g.name;
    EXPECT_DOUBLE_EQ(r.energy, 0.0) << g.name;
    EXPECT_FALSE(r.flipped);
    const auto e = evaluate_pair(r.correspondence.pairs(), unique_labels(g), unique_labels(g));
    EXPECT_DOUBLE_EQ(e.fine.precision, 1.0);
    EXPECT_DOUBLE_EQ(e.fine.recall, 1.0);
  }
}

TEST(Baseline, InvariantToTurnScaleAndShift) {
  const StructureGraph chair = simple_chair();
  for (double turn : {std::numbers::pi / 2, -std::numbers::pi / 2, std::numbers::pi, 0.3}) {
    StructureGraph moved = chair;
    Affine3 map = Affine3::Identity();
    map.translate(Vec3(3.0, -2.0, 0.5));
    map.rotate(Eigen::AngleAxisd(turn, Vec3::UnitZ()));
    map.scale(2.5);
    moved.transform(map);
    const BaselineResult r = correspond_baseline(chair, moved);
    EXPECT_EQ(r.correspondence.pairs(), identity_pairs(chair)) << "turn " << turn;
    EXPECT_LT(r.energy, 1e-6) << "turn " << turn;
  }
}

TEST(Baseline, DeterministicAndSymmetricInCount) {
  const StructureGraph a = simple_chair(), b = simple_table();
  const BaselineResult r1 = correspond_baseline(a, b), r2 = correspond_baseline(a, b);
  EXPECT_EQ(r1.correspondence, r2.correspondence);
  EXPECT_EQ(r1.energy, r2.energy);
  EXPECT_TRUE(std::isfinite(r1.energy));
  EXPECT_GE(r1.energy, 0.0);
  EXPECT_LE(r1.energy, 1.0);
  ASSERT_EQ(r1.match_costs.size(), r1.correspondence.matches.size());
  for (double c : r1.match_costs) EXPECT_LE(c, 0.5);
  // Every match is 1→1, 1→many or many→1, never many→many.
  for (const PartMatch& m : r1.correspondence.matches) EXPECT_TRUE(m.source.size() == 1 || m.target.size() == 1);
}

TEST(Baseline, DegenerateInputsStayFinite) {
  const StructureGraph single = single_part_graph();
  const BaselineResult self = correspond_baseline(single, single);
  EXPECT_EQ(self.correspondence.pairs(), identity_pairs(single));
  EXPECT_TRUE(std::isfinite(correspond_baseline(single, simple_table()).energy));
  EXPECT_TRUE(std::isfinite(correspond_baseline(disconnected_graph(), simple_chair()).energy));

  // Flat: every part in the plane z = 0 (zero height), and a point-like part.
  GraphBuilder flat("flat");
  flat.add_sheet("plate", flat_sheet({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
  flat.add_curve("rod", line_curve({0, 0, 0}, {1, 1, 0}));
  flat.add_curve("dot", line_curve({0.5, 0.5, 0}, {0.5, 0.5, 0}, 4));
  const StructureGraph f = flat.build();
  const BaselineResult ff = correspond_baseline(f, f);
  EXPECT_EQ(ff.correspondence.pairs(), identity_pairs(f));
  EXPECT_TRUE(std::isfinite(correspond_baseline(f, simple_chair()).energy));

  // All parts at one point: every distance is zero.
  GraphBuilder point("point");
  point.add_curve("a", line_curve({1, 1, 1}, {1, 1, 1}, 4));
  point.add_curve("b", line_curve({1, 1, 1}, {1, 1, 1}, 4));
  const BaselineResult pp = correspond_baseline(point.build(), point.build());
  EXPECT_TRUE(std::isfinite(pp.energy));
  EXPECT_FALSE(pp.correspondence.matches.empty());
}

TEST(Baseline, RejectsEmptyAndNonFiniteShapes) {
  EXPECT_THROW((void)correspond_baseline(StructureGraph{}, simple_chair()), InvalidInput);
  StructureGraph bad = simple_chair();
  bad.parts[PartId(0)].controls()[0].x() = std::nan("");
  EXPECT_THROW((void)correspond_baseline(bad, simple_chair()), InvalidInput);
}

TEST(Baseline, RequireSameKindNeverPairsCurvesWithSheets) {
  const BaselineResult r = correspond_baseline(simple_chair(), simple_table(), {.require_same_kind = true});
  const StructureGraph a = simple_chair(), b = simple_table();
  for (const auto& [s, t] : r.correspondence.pairs()) EXPECT_EQ(a.parts[s].kind(), b.parts[t].kind());
}

TEST(Baseline, GeneratedShapesAgainstThemselves) {
  // Every category, noisy and exact: a shape matched with itself keeps every part on itself and
  // claims nothing the labels contradict (parts may also join same-label neighbours, e.g. spokes).
  using Generator = GeneratedShape (*)(const ShapeOptions&, std::uint64_t);
  for (Generator generate : {&generate_chair, &generate_table, &generate_bed, &generate_velocipede, &generate_airplane})
    for (bool exact : {false, true}) {
      const GeneratedShape g = generate({.exact = exact}, 11);
      const BaselineResult r = correspond_baseline(g.graph, g.graph);
      const auto pairs = r.correspondence.pairs();
      for (PartId p : g.graph.parts.ids())
        EXPECT_TRUE(std::binary_search(pairs.begin(), pairs.end(), PartPair{p, p})) << g.graph.name << " part " << p.value;
      EXPECT_DOUBLE_EQ(evaluate_pair(pairs, g.labels, g.labels).fine.precision, 1.0) << g.graph.name << (exact ? " exact" : "");
      EXPECT_FALSE(r.flipped) << g.graph.name;
    }
}

TEST(Baseline, RealChairPairAgainstItsCorrespondenceTxt) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const StructureGraph source = storage::read_shape(dir / "Source" / "SimpleChair1.xml", {.load_meshes = false});
  const StructureGraph target = storage::read_shape(dir / "Target" / "shortChair01.xml", {.load_meshes = false});
  const auto truth =
      ground_truth_pairs(resolve_names(storage::read_correspondence_txt(dir / "correspondence.txt"), source, target));
  ASSERT_EQ(truth.size(), 10u);  // 7 one-to-one records and Back → {BarTop, BarMiddle, BarBottom}
  const BaselineResult r = correspond_baseline(source, target);
  const PairScore score = score_pairs(r.correspondence.pairs(), truth);
  std::cout << "baseline on SimpleChair1 → shortChair01 vs correspondence.txt: precision " << score.precision << " ("
            << score.correct << "/" << score.predicted << "), recall " << score.recall << " (" << score.correct << "/"
            << score.truth << "), energy " << r.energy << (r.flipped ? ", flipped" : "") << "\n";
  for (const auto& [s, t] : r.correspondence.pairs())
    std::cout << "  " << source.parts[s].name << " -> " << target.parts[t].name << "\n";
  ::testing::Test::RecordProperty("precision", std::to_string(score.precision));
  ::testing::Test::RecordProperty("recall", std::to_string(score.recall));
  EXPECT_TRUE(std::isfinite(r.energy));
  // The four legs and the seat are unambiguous in both chairs; a baseline that misses them is broken.
  EXPECT_GE(score.correct, 5u);
  EXPECT_EQ(correspond_baseline(source, target).correspondence, r.correspondence);
}

}  // namespace
}  // namespace topomorph
