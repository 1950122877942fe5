// SPDX-License-Identifier: GPL-3.0-or-later
// Classical MDS by the block Krylov eigensolver against a dense eigen-decomposition, and the stress.
#include "core/collection/classical_mds.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "core/common/errors.h"
#include "tests/core/collection/matrices.h"

namespace topomorph {
namespace {

// The two largest eigenvalues of B = −½ J D⁽²⁾ J on the space orthogonal to the constant vector
// (B's null vector, which carries no configuration), densely: the constant direction is shifted far
// below the spectrum.
std::array<double, 2> dense_top_eigenvalues(const DistanceMatrix& d) {
  const auto n = static_cast<Eigen::Index>(d.size());
  Eigen::MatrixXd sq(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) sq(i, j) = std::pow(d(static_cast<std::size_t>(i), static_cast<std::size_t>(j)), 2);
  const Eigen::MatrixXd j = Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  Eigen::MatrixXd b = -0.5 * j * sq * j;
  b -= (1e3 * (b.norm() + 1.0) / static_cast<double>(n)) * Eigen::MatrixXd::Ones(n, n);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(b);
  return {eig.eigenvalues()(n - 1), eig.eigenvalues()(n - 2)};
}

double max_distance_error(const DistanceMatrix& d, const std::vector<Vec2>& points) {
  double worst = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < points.size(); ++j) worst = std::max(worst, std::abs((points[i] - points[j]).norm() - d(i, j)));
  return worst;
}

TEST(ClassicalMds, RecoversAPlanarConfiguration) {
  Rng rng(5);
  std::vector<Vec2> points;
  for (int i = 0; i < 80; ++i) points.emplace_back(rng.uniform(-3, 3), rng.uniform(-1, 1));
  const DistanceMatrix d = testing::planar_distances(points);
  const MdsResult r = embed_mds(d);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(max_distance_error(d, r.points), 1e-6);
  EXPECT_LT(kruskal_stress(d, r.points), 1e-8);
}

TEST(ClassicalMds, MatchesADenseEigensolverOnNonEuclideanDistances) {
  for (std::size_t n : {3, 17, 120, 400}) {
    const DistanceMatrix d = testing::random_distances(n, 100 + n);
    const MdsResult r = embed_mds(d);
    const std::array<double, 2> expected = dense_top_eigenvalues(d);
    EXPECT_TRUE(r.converged) << n;
    EXPECT_NEAR(r.eigenvalues[0], expected[0], 1e-7 * expected[0]) << n;
    EXPECT_NEAR(r.eigenvalues[1], expected[1], 1e-7 * expected[0]) << n;
  }
}

TEST(ClassicalMds, RestartsWhenTheBasisIsFull) {
  const DistanceMatrix d = testing::random_distances(300, 77);
  const MdsResult r = embed_mds(d, {.block_size = 2, .max_basis = 8});
  const std::array<double, 2> expected = dense_top_eigenvalues(d);
  EXPECT_GT(r.restarts, 0u);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.eigenvalues[0], expected[0], 1e-7 * expected[0]);
  EXPECT_NEAR(r.eigenvalues[1], expected[1], 1e-7 * expected[0]);
}

TEST(ClassicalMds, FindsARepeatedTopEigenvalue) {
  // A regular hexagon: B has one double eigenvalue; both coordinates must come out.
  std::vector<Vec2> hexagon;
  for (int k = 0; k < 6; ++k) hexagon.emplace_back(std::cos(k * std::numbers::pi / 3), std::sin(k * std::numbers::pi / 3));
  const DistanceMatrix d = testing::planar_distances(hexagon);
  const MdsResult r = embed_mds(d);
  EXPECT_NEAR(r.eigenvalues[0], 3.0, 1e-9);
  EXPECT_NEAR(r.eigenvalues[1], 3.0, 1e-9);
  EXPECT_LT(max_distance_error(d, r.points), 1e-8);
}

TEST(ClassicalMds, IsDeterministicWithFixedSigns) {
  const DistanceMatrix d = testing::random_distances(60, 3);
  const MdsResult a = embed_mds(d), b = embed_mds(d);
  EXPECT_EQ(a.points, b.points);
  for (int axis = 0; axis < 2; ++axis) {
    std::size_t at = 0;
    for (std::size_t i = 1; i < a.points.size(); ++i)
      if (std::abs(a.points[i][axis]) > std::abs(a.points[at][axis])) at = i;
    EXPECT_GT(a.points[at][axis], 0.0);
  }
}

TEST(ClassicalMds, SmallAndDegenerateInputs) {
  EXPECT_EQ(embed_mds(DistanceMatrix(1)).points, std::vector<Vec2>{Vec2::Zero()});
  const MdsResult two = embed_mds(testing::planar_distances({{0, 0}, {0, 3}}));
  EXPECT_NEAR((two.points[0] - two.points[1]).norm(), 3.0, 1e-12);
  DistanceMatrix zeros(4);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = i + 1; j < 4; ++j) zeros.set_symmetric(i, j, 0.0);
  const MdsResult z = embed_mds(zeros);
  for (const Vec2& p : z.points) EXPECT_EQ(p, Vec2::Zero());
  EXPECT_EQ(kruskal_stress(zeros, z.points), 0.0);
  EXPECT_THROW((void)embed_mds(zeros, {.block_size = 0}), InvalidInput);
  DistanceMatrix directed = testing::random_distances(4, 1);
  directed.set(0, 1, 5.0);
  EXPECT_THROW((void)embed_mds(directed), InvalidInput);
}

TEST(KruskalStress, ByHandAndWithMissingPairs) {
  // Embedded distances 1, 1, √2 for input distances 1, 2, √2: misfit (2 − 1)² = 1, spread 1 + 1 + 2.
  DistanceMatrix d = testing::planar_distances({{0, 0}, {1, 0}, {0, 1}});
  d.set_symmetric(0, 2, 2.0);
  const std::vector<Vec2> points{{0, 0}, {1, 0}, {0, 1}};
  EXPECT_DOUBLE_EQ(kruskal_stress(d, points), std::sqrt(1.0 / 4.0));
  d.set_symmetric(0, 2, std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(kruskal_stress(d, points), 0.0);
  EXPECT_THROW((void)kruskal_stress(d, {{0, 0}}), InvalidInput);
}

}  // namespace
}  // namespace topomorph
