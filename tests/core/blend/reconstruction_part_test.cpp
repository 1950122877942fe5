// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/blend/part_surface.h and reconstruct_part.h: a blended part's mesh on demand.
// Box tolerance: a reconstructed part's box lies within 6% of the expected box's diagonal of the
// box the in-between skeleton and the interpolated thickness predict (each of the six sides);
// the mesher's facet distance is 0.4 cells (≈ 0.35% of the part's largest side at depth 7) and the
// implicit rounds edges by about one cell, so 6% leaves room for the rounding of a thin part's rim.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <thread>

#include "core/blend/part_surface.h"
#include "core/blend/reconstruct_part.h"
#include "core/common/errors.h"
#include "core/synthetic/collection.h"
#include "core/synthetic/plate_mesh.h"
#include "core/synthetic/tube_mesh.h"
#include "storage/shape_io.h"
#include "tests/core/blend/reconstruction_fixtures.h"
#include "tests/support/graph_builders.h"
#include "tests/support/shared_data.h"

namespace topomorph {
namespace {

using testing::flat_sheet;
using testing::line_curve;

// A slanted leg and the same leg longer and thicker: one curve pair in one parametrisation.
struct TubePair {
  BSplineCurve source = line_curve({0, 0, 0}, {0.05, 0.02, 0.45}, 6);
  BSplineCurve target = line_curve({0.1, 0, 0}, {0.2, 0.05, 0.7}, 6);
  TriangleMesh source_mesh = tube_mesh(source, {.radius = 0.02, .sides = 16});
  TriangleMesh target_mesh = tube_mesh(target, {.radius = 0.035, .sides = 16});
};

// A seat and a larger, thicker seat.
struct PlatePair {
  BSplineSheet source = flat_sheet({0, 0, 0.4}, {0.45, 0, 0}, {0, 0.4, 0}, 4);
  BSplineSheet target = flat_sheet({-0.05, 0, 0.45}, {0.6, 0, 0}, {0, 0.5, 0.05}, 4);
  TriangleMesh source_mesh = plate_mesh(source, {.thickness = 0.03});
  TriangleMesh target_mesh = plate_mesh(target, {.thickness = 0.05});
};

template <typename G>
G lerp(const G& a, const G& b, double t) {
  G out = a;
  for (std::size_t i = 0; i < out.controls().size(); ++i) out.controls()[i] = (1.0 - t) * a.controls()[i] + t * b.controls()[i];
  return out;
}

// Every side of `got` within tolerance × diagonal of `want`'s.
void expect_box_near(const Box3& got, const Box3& want, double tolerance) {
  const double slack = tolerance * want.diagonal().norm();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(got.min()[a], want.min()[a], slack) << "axis " << a;
    EXPECT_NEAR(got.max()[a], want.max()[a], slack) << "axis " << a;
  }
}

void expect_finite(const TriangleMesh& m) {
  for (const Vec3& v : m.vertices) ASSERT_TRUE(v.allFinite());
}

// The box of a tube of `radius` around a straight curve (the skeleton's control box, padded).
Box3 tube_box(const BSplineCurve& c, double radius) {
  Box3 b = bounding_box(c.sample(64));
  const Vec3 d = (c.controls().back() - c.controls().front()).normalized();
  // A disc of radius r perpendicular to d spans r·sqrt(1 − d_a²) along axis a.
  for (int a = 0; a < 3; ++a) {
    const double r = radius * std::sqrt(std::max(0.0, 1.0 - d[a] * d[a]));
    b.extend(Vec3(b.min() - r * Vec3::Unit(a)));
    b.extend(Vec3(b.max() + r * Vec3::Unit(a)));
  }
  return b;
}

TEST(ReconstructPart, TubeInBetweenIsClosedFiniteAndInItsSkeletonBox) {
  const TubePair p;
  const PartSurfacePair pair = prepare_part_surface("leg", p.source, &p.source_mesh, p.target, &p.target_mesh);
  EXPECT_EQ(pair.rays().size(), pair.stats().samples[0] + pair.stats().samples[1]);
  EXPECT_LE(pair.stats().samples[0], PartSurfaceOptions{}.max_samples);
  const BSplineCurve mid = lerp(p.source, p.target, 0.5);
  EXPECT_EQ(plan_part_mesh(pair, mid, 0.5).method, PartMeshMethod::Reconstruct);
  const TriangleMesh m = reconstruct_part(pair, mid, 0.5);
  ASSERT_FALSE(m.faces.empty());
  EXPECT_EQ(testing::closed_oriented_problem(m), "");
  EXPECT_GT(m.signed_volume(), 0.0);
  expect_finite(m);
  expect_box_near(m.bounding_box(), tube_box(mid, 0.5 * (0.02 + 0.035)), 0.06);
}

TEST(ReconstructPart, PlateInBetweenIsClosedFiniteAndInItsSkeletonBox) {
  const PlatePair p;
  const PartSurfacePair pair = prepare_part_surface("seat", p.source, &p.source_mesh, p.target, &p.target_mesh);
  const BSplineSheet mid = lerp(p.source, p.target, 0.5);
  const TriangleMesh m = reconstruct_part(pair, mid, 0.5);
  ASSERT_FALSE(m.faces.empty());
  EXPECT_EQ(testing::closed_oriented_problem(m), "");
  expect_finite(m);
  // The plate of the mid sheet at the mid thickness.
  expect_box_near(m.bounding_box(), plate_mesh(mid, {.thickness = 0.04}).bounding_box(), 0.06);
}

TEST(ReconstructPart, EndsReproduceTheInputMeshes) {
  ReconstructOptions forced;
  forced.copy_unchanged = false;
  forced.deform_at_ends = false;
  const TubePair tube;
  const PartSurfacePair a = prepare_part_surface("leg", tube.source, &tube.source_mesh, tube.target, &tube.target_mesh);
  const PlatePair plate;
  const PartSurfacePair b = prepare_part_surface("seat", plate.source, &plate.source_mesh, plate.target, &plate.target_mesh);
  for (const PartSurfacePair* pair : {&a, &b})
    for (const double t : {0.0, 1.0}) {
      const PairSide side = t == 0.0 ? PairSide::Source : PairSide::Target;
      const TriangleMesh& input = *pair->mesh(side);
      const TriangleMesh m = reconstruct_part(*pair, pair->skeleton(side), t, forced);
      ASSERT_FALSE(m.faces.empty()) << pair->name() << " t " << t;
      EXPECT_EQ(testing::closed_oriented_problem(m), "") << pair->name() << " t " << t;
      EXPECT_LT(testing::mean_surface_distance(m, input), 0.02 * testing::diagonal(input)) << pair->name() << " t " << t;
    }
}

TEST(ReconstructPart, PoissonAlternativeIsClosedAndNearTheInput) {
  const TubePair p;
  // CGAL Poisson is slow (the bench compares both methods at full resolution): a coarser sampling
  // and depth 5 keep this test fast while still exercising the whole Poisson path.
  PartSurfaceOptions coarse;
  coarse.depth = 5;
  coarse.max_samples = 1500;
  coarse.max_vertex_samples = 400;
  const PartSurfacePair pair = prepare_part_surface("leg", p.source, &p.source_mesh, p.target, &p.target_mesh, coarse);
  ReconstructOptions o;
  o.method = SurfaceMethod::Poisson;
  o.depth = 5;
  o.copy_unchanged = false;
  o.deform_at_ends = false;
  const TriangleMesh m = reconstruct_part(pair, p.source, 0.0, o);
  ASSERT_FALSE(m.faces.empty());
  EXPECT_EQ(testing::closed_oriented_problem(m), "");
  EXPECT_LT(testing::mean_surface_distance(m, p.source_mesh), 0.03 * testing::diagonal(p.source_mesh));
}

TEST(ReconstructPart, UnchangedPartsAreExactTranslatedCopies) {
  const TubePair p;
  const PartSurfacePair pair = prepare_part_surface("leg", p.source, &p.source_mesh, p.target, &p.target_mesh);
  const Vec3 shift(0.3, -0.2, 0.125);
  BSplineCurve moved = p.source;
  moved.transform(Affine3(Eigen::Translation3d(shift)));
  const PartMeshPlan plan = plan_part_mesh(pair, moved, 0.0);
  EXPECT_EQ(plan.method, PartMeshMethod::CopySource);
  const TriangleMesh m = reconstruct_part(pair, moved, 0.0);
  ASSERT_EQ(m.vertices.size(), p.source_mesh.vertices.size());
  EXPECT_EQ(m.faces, p.source_mesh.faces);
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    EXPECT_EQ(m.vertices[i], Vec3(p.source_mesh.vertices[i] + plan.translation));
  EXPECT_LT((plan.translation - shift).norm(), 1e-12);
  // The target end likewise; in mid-blend the part is reconstructed even if it equals an input.
  EXPECT_EQ(plan_part_mesh(pair, p.target, 1.0).method, PartMeshMethod::CopyTarget);
  EXPECT_EQ(reconstruct_part(pair, p.target, 1.0).vertices, p.target_mesh.vertices);
  EXPECT_EQ(plan_part_mesh(pair, p.source, 0.5).method, PartMeshMethod::Reconstruct);
  // A part at its end whose skeleton was bent by relinking is the deformed input mesh.
  BSplineCurve bent = p.source;
  bent.controls().back() += Vec3(0.1, 0, 0);
  EXPECT_EQ(plan_part_mesh(pair, bent, 0.0).method, PartMeshMethod::DeformSource);
  const TriangleMesh d = reconstruct_part(pair, bent, 0.0);
  EXPECT_EQ(d.faces, p.source_mesh.faces);
}

TEST(ReconstructPart, GrownPartThickensWithItsExtentFromNothing) {
  const TubePair p;
  // Grown: no source mesh; the source skeleton is the seed (collapsed to the contact point).
  BSplineCurve seed = p.target;
  for (Vec3& c : seed.controls()) c = p.target.controls().front();
  const PartSurfacePair pair = prepare_part_surface("arm", seed, nullptr, p.target, &p.target_mesh);
  EXPECT_FALSE(pair.has_mesh(PairSide::Source));
  EXPECT_EQ(plan_part_mesh(pair, seed, 0.0).method, PartMeshMethod::Empty);
  EXPECT_TRUE(reconstruct_part(pair, seed, 0.0).faces.empty());
  const BSplineCurve half = lerp(seed, p.target, 0.5);
  const PartMeshPlan plan = plan_part_mesh(pair, half, 0.5);
  EXPECT_EQ(plan.method, PartMeshMethod::Reconstruct);
  EXPECT_NEAR(plan.thickness_scale, 0.5, 1e-6);
  const TriangleMesh m = reconstruct_part(pair, half, 0.5);
  ASSERT_FALSE(m.faces.empty());
  EXPECT_EQ(testing::closed_oriented_problem(m), "");
  expect_box_near(m.bounding_box(), tube_box(half, 0.5 * 0.035), 0.08);
  // Fully grown, it is the target mesh (a copy: the skeleton is the target's).
  EXPECT_EQ(plan_part_mesh(pair, p.target, 1.0).method, PartMeshMethod::CopyTarget);
}

TEST(ReconstructPart, ShrunkPartKeepsItsSourceShapeWhileShrinking) {
  const PlatePair p;
  BSplineSheet gone = p.source;
  for (Vec3& c : gone.controls()) c = p.source.controls().front();
  const PartSurfacePair pair = prepare_part_surface("shelf", p.source, &p.source_mesh, gone, nullptr);
  const BSplineSheet most = lerp(p.source, gone, 0.25);
  const PartMeshPlan plan = plan_part_mesh(pair, most, 0.25);
  EXPECT_NEAR(plan.thickness_scale, 0.75, 1e-6);
  const TriangleMesh m = reconstruct_part(pair, most, 0.25);
  ASSERT_FALSE(m.faces.empty());
  EXPECT_EQ(testing::closed_oriented_problem(m), "");
  expect_box_near(m.bounding_box(), plate_mesh(most, {.thickness = 0.75 * 0.03}).bounding_box(), 0.08);
  EXPECT_EQ(plan_part_mesh(pair, gone, 1.0).method, PartMeshMethod::Empty);
}

TEST(ReconstructPart, SheetMeshMatchedToACurveIsEncodedAroundTheCurve) {
  // A back panel (sheet) matched to a bar (curve) arrives as two curves: the panel's middle row
  // and the bar. The panel's mesh is encoded around its middle row.
  const BSplineSheet panel = flat_sheet({0, 0, 0.5}, {0.4, 0, 0}, {0, 0, 0.3}, 4);
  const TriangleMesh panel_mesh = plate_mesh(panel, {.thickness = 0.025});
  const BSplineCurve row = line_curve({0, 0, 0.65}, {0.4, 0, 0.65}, 4);
  const BSplineCurve bar = line_curve({0, 0, 0.7}, {0.4, 0, 0.7}, 4);
  const TriangleMesh bar_mesh = tube_mesh(bar, {.radius = 0.015, .sides = 12});
  const PartSurfacePair pair = prepare_part_surface("back", row, &panel_mesh, bar, &bar_mesh);
  ReconstructOptions forced;
  forced.copy_unchanged = false;
  forced.deform_at_ends = false;
  const TriangleMesh start = reconstruct_part(pair, row, 0.0, forced);
  ASSERT_FALSE(start.faces.empty());
  EXPECT_EQ(testing::closed_oriented_problem(start), "");
  EXPECT_LT(testing::mean_surface_distance(start, panel_mesh), 0.03 * testing::diagonal(panel_mesh));
  const BSplineCurve mid = lerp(row, bar, 0.5);
  const TriangleMesh m = reconstruct_part(pair, mid, 0.5);
  ASSERT_FALSE(m.faces.empty());
  EXPECT_EQ(testing::closed_oriented_problem(m), "");
  expect_finite(m);
  // Between the panel's height and the bar's: a strip around the mid row, narrower than the panel.
  const Box3 b = m.bounding_box();
  EXPECT_LT(b.sizes().z(), panel_mesh.bounding_box().sizes().z());
  EXPECT_GT(b.sizes().z(), bar_mesh.bounding_box().sizes().z());
  EXPECT_NEAR(b.center().z(), 0.675, 0.02);
}

TEST(ReconstructPart, SameInputSameBytesOnAnyThread) {
  const PlatePair p;
  const PartSurfacePair pair = prepare_part_surface("seat", p.source, &p.source_mesh, p.target, &p.target_mesh);
  const BSplineSheet mid = lerp(p.source, p.target, 0.3);
  const TriangleMesh first = reconstruct_part(pair, mid, 0.3);
  TriangleMesh a, b;
  std::thread ta([&] { a = reconstruct_part(pair, mid, 0.3); });
  std::thread tb([&] { b = reconstruct_part(pair, mid, 0.3); });
  ta.join();
  tb.join();
  for (const TriangleMesh* m : {&a, &b}) {
    EXPECT_EQ(m->faces, first.faces);
    EXPECT_EQ(m->vertices, first.vertices);
  }
  const PartSurfacePair again = prepare_part_surface("seat", p.source, &p.source_mesh, p.target, &p.target_mesh);
  ASSERT_EQ(again.rays().size(), pair.rays().size());
  for (std::size_t i = 0; i < pair.rays().size(); ++i) EXPECT_EQ(again.rays()[i].offset, pair.rays()[i].offset);
}

// The InvalidInput message of `f`, or "" when it does not throw one.
template <typename F>
std::string invalid_input_message(F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(ReconstructPart, BadInputNamesThePart) {
  const TubePair p;
  const PlatePair plate;
  BSplineCurve nan = p.source;
  nan.controls()[2].x() = std::numeric_limits<double>::quiet_NaN();
  const auto contains = [](const std::string& message, const std::string& what) {
    return message.find("'leg'") != std::string::npos && message.find(what) != std::string::npos;
  };
  EXPECT_TRUE(
      contains(invalid_input_message([&] { (void)prepare_part_surface("leg", nan, &p.source_mesh, p.target, &p.target_mesh); }),
               "not finite"));
  EXPECT_TRUE(contains(
      invalid_input_message([&] { (void)prepare_part_surface("leg", p.source, &p.source_mesh, plate.target, &p.target_mesh); }),
      "sheet"));
  EXPECT_TRUE(
      contains(invalid_input_message([&] {
                 (void)prepare_part_surface("leg", p.source, &p.source_mesh, line_curve({0, 0, 0}, {0, 0, 1}, 9), &p.target_mesh);
               }),
               "controls"));
  const TriangleMesh empty;
  EXPECT_TRUE(contains(
      invalid_input_message([&] { (void)prepare_part_surface("leg", p.source, &empty, p.target, &p.target_mesh); }), "empty"));
  EXPECT_TRUE(
      contains(invalid_input_message([&] { (void)prepare_part_surface("leg", p.source, nullptr, p.target, nullptr); }), "mesh"));
  TriangleMesh broken = p.source_mesh;
  broken.vertices[3].y() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(
      contains(invalid_input_message([&] { (void)prepare_part_surface("leg", p.source, &broken, p.target, &p.target_mesh); }),
               "vertex 3"));
  const PartSurfacePair pair = prepare_part_surface("leg", p.source, &p.source_mesh, p.target, &p.target_mesh);
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reconstruct_part(pair, nan, 0.5); }), "not finite"));
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reconstruct_part(pair, plate.source, 0.5); }), "sheet"));
  EXPECT_TRUE(contains(invalid_input_message([&] { (void)reconstruct_part(pair, p.source, 1.5); }), "local t"));
}

TEST(ReconstructPart, BenchmarkChairPartsAreClosedInMidBlend) {
  const GeneratedShape a = generate_shape(Category::Chair, {}, shape_seed(7, Category::Chair, 0));
  const GeneratedShape b = generate_shape(Category::Chair, {}, shape_seed(7, Category::Chair, 1));
  const std::vector<testing::PartPairCase> cases = testing::matched_part_pairs(a.graph, b.graph);
  ASSERT_GE(cases.size(), 6u);
  // Every third pair keeps the test fast; the bench runs them all.
  for (std::size_t k = 0; k < cases.size(); k += 3) {
    const auto& c = cases[k];
    const PartSurfacePair pair = prepare_part_surface(c.name, c.source, &c.source_mesh, c.target, &c.target_mesh);
    PartGeometry mid = c.source;
    std::visit(
        [&](auto& g) {
          const auto& other = std::visit([](const auto& x) -> const std::vector<Vec3>& { return x.controls(); }, c.target);
          for (std::size_t i = 0; i < g.controls().size(); ++i) g.controls()[i] = 0.5 * (g.controls()[i] + other[i]);
        },
        mid);
    const TriangleMesh m = reconstruct_part(pair, mid, 0.5);
    ASSERT_FALSE(m.faces.empty()) << c.name;
    EXPECT_EQ(testing::closed_oriented_problem(m), "") << c.name;
    expect_finite(m);
  }
}

TEST(ReconstructPart, AuthorsChairPartsReproduceAtTheirEnds) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const StructureGraph s = storage::read_shape(dir / "Source" / "SimpleChair1.xml");
  const StructureGraph t = storage::read_shape(dir / "Target" / "shortChair01.xml");
  const std::vector<testing::PartPairCase> cases = testing::matched_part_pairs(s, t);
  ASSERT_FALSE(cases.empty());
  ReconstructOptions forced;
  forced.copy_unchanged = false;
  forced.deform_at_ends = false;
  std::size_t checked = 0;
  for (std::size_t k = 0; k < cases.size(); k += 2, ++checked) {
    const auto& c = cases[k];
    const PartSurfacePair pair = prepare_part_surface(c.name, c.source, &c.source_mesh, c.target, &c.target_mesh);
    const TriangleMesh m = reconstruct_part(pair, c.source, 0.0, forced);
    ASSERT_FALSE(m.faces.empty()) << c.name;
    EXPECT_EQ(testing::closed_oriented_problem(m), "") << c.name;
    EXPECT_LT(testing::mean_surface_distance(m, c.source_mesh), 0.03 * testing::diagonal(c.source_mesh)) << c.name;
  }
  EXPECT_GE(checked, 2u);
}

}  // namespace
}  // namespace topomorph
