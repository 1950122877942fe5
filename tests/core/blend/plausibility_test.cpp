// SPDX-License-Identifier: GPL-3.0-or-later
// Implausibility filters (thesis §4.4.6): the inputs pass; constructed implausible in-betweens fail.
#include "core/blend/plausibility.h"

#include <gtest/gtest.h>

#include "core/blend/blend_order.h"
#include "core/blend/inbetween.h"
#include "tests/core/blend/blend_fixtures.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

// A symmetric chair-like pair: both inputs are mirror-symmetric about x = 0.
testing::BlendPair symmetric_pair() { return testing::split_clone_pair(); }

InBetween moved(InBetween ib, const std::string& part, const Vec3& by) {
  for (Part& p : ib.graph.parts)
    if (p.name == part) {
      Affine3 map = Affine3::Identity();
      map.translation() = by;
      p.transform(map);
    }
  return ib;
}

TEST(Plausibility, InputsPassEveryFilter) {
  const testing::BlendPair pair = symmetric_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  EXPECT_TRUE(plan.global_symmetry().both_symmetric);
  EXPECT_LT(plan.global_symmetry().source.deviation, 0.01 * plan.scale());
  EXPECT_NEAR(std::abs(plan.global_symmetry().source.normal.x()), 1.0, 1e-3);  // the x = 0 plane
  const BlendOrder order = default_blend_order(plan);
  for (double t : {0.0, 1.0}) {
    const InBetween ib = evaluate_inbetween(plan, order, t);
    EXPECT_TRUE(ib.scores.global_checked);
    EXPECT_GT(ib.scores.groups_checked, 0u);
    EXPECT_GT(ib.scores.contacts_checked, 0u);
    EXPECT_TRUE(ib.scores.is_plausible()) << t;
    EXPECT_NEAR(ib.scores.score(), 1.0, 0.02);
    EXPECT_EQ(score_inbetween(plan, ib), ib.scores);  // re-scoring the graph as emitted agrees
  }
}

TEST(Plausibility, RejectsABrokenContact) {
  const testing::BlendPair pair = symmetric_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const InBetween source = evaluate_inbetween(plan, default_blend_order(plan), 0.0);
  // Lift both posts (keeps symmetry) off the seat by 10 % of ℓ.
  const InBetween lifted = moved(moved(source, "post_l", {0, 0, 0.1 * plan.scale()}), "post_r", {0, 0, 0.1 * plan.scale()});
  const PlausibilityScores s = score_inbetween(plan, lifted);
  EXPECT_TRUE(s.contact_rejected);
  EXPECT_NEAR(s.contact, 0.1, 1e-6);
  EXPECT_FALSE(s.group_rejected);
  EXPECT_FALSE(s.is_plausible());
  EXPECT_LT(s.contact_score(), 1.0);
}

TEST(Plausibility, RejectsABrokenGroupAndGlobalSymmetry) {
  const testing::BlendPair pair = symmetric_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const InBetween source = evaluate_inbetween(plan, default_blend_order(plan), 0.0);
  // One post moved sideways and up: the post pair is no longer a mirror pair, nor the shape.
  const InBetween skewed = moved(source, "post_l", {-0.15 * plan.scale(), 0.1 * plan.scale(), 0.12 * plan.scale()});
  const PlausibilityScores s = score_inbetween(plan, skewed);
  EXPECT_TRUE(s.group_rejected);
  EXPECT_GT(s.group_symmetry, 0.05);
  EXPECT_TRUE(s.global_rejected);
  EXPECT_GT(s.global_symmetry, 0.1);
}

TEST(Plausibility, ReflectionAndRotationDeviationsMatchTheirDefinitions) {
  const auto line = [](const Vec3& a, const Vec3& b, std::size_t n) { return testing::line_curve(a, b).sample(n); };
  // Mirror images about x = 0.
  const auto qa = line({0.3, 0, 0}, {0.5, 0, 1}, 7), ra = line({0.3, 0, 0}, {0.5, 0, 1}, 25);
  const auto qb = line({-0.3, 0, 0}, {-0.5, 0, 1}, 7), rb = line({-0.3, 0, 0}, {-0.5, 0, 1}, 25);
  EXPECT_LT(detail::reflection_deviation(qa, ra, qb, rb), 1e-9);
  const auto qc = line({-0.3, 0, 0}, {-0.3, 0.4, 1}, 7), rc = line({-0.3, 0, 0}, {-0.3, 0.4, 1}, 25);
  EXPECT_GT(detail::reflection_deviation(qa, ra, qc, rc), 0.1);
  // Four legs on a rectangle: only a half turn maps them onto each other.
  std::vector<std::vector<Vec3>> q, r;
  for (const Vec3& c : {Vec3(0.6, 0.3, 0), Vec3(-0.6, 0.3, 0), Vec3(-0.6, -0.3, 0), Vec3(0.6, -0.3, 0)}) {
    q.push_back(line(c, c + Vec3(0, 0, 0.7), 7));
    r.push_back(line(c, c + Vec3(0, 0, 0.7), 25));
  }
  const std::vector<std::span<const Vec3>> qs(q.begin(), q.end()), rs(r.begin(), r.end());
  EXPECT_LT(detail::rotation_deviation(qs, rs), 1e-6);
  q[0] = line({0.9, 0.3, 0}, {0.9, 0.3, 0.7}, 7);
  r[0] = line({0.9, 0.3, 0}, {0.9, 0.3, 0.7}, 25);
  const std::vector<std::span<const Vec3>> qs2(q.begin(), q.end()), rs2(r.begin(), r.end());
  EXPECT_GT(detail::rotation_deviation(qs2, rs2), 0.1);
}

TEST(Plausibility, HausdorffStopsEarlyWithoutChangingTheAnswer) {
  std::vector<Vec3> a, b;
  for (int i = 0; i < 50; ++i) {
    a.emplace_back(i * 0.01, 0, 0);
    b.emplace_back(i * 0.01, 0.02 * (i % 3), 0);
  }
  double brute = 0.0;
  for (const Vec3& p : a) {
    double best = 1e300;
    for (const Vec3& q : b) best = std::min(best, (p - q).norm());
    brute = std::max(brute, best);
  }
  EXPECT_DOUBLE_EQ(detail::directed_hausdorff(a, b), brute);
}

}  // namespace
}  // namespace topomorph
