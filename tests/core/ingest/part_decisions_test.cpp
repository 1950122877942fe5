// SPDX-License-Identifier: GPL-3.0-or-later
// Each per-part decision of ingestion on hand-made meshes: mesh checks, middle paths, sheet or
// curve, curve and sheet fits, contacts, symmetry groups.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/common/errors.h"
#include "core/geometry/cgal/mesh_proximity.h"
#include "core/geometry/cgal/skeletonize.h"
#include "core/ingest/classify_part.h"
#include "core/ingest/curve_path.h"
#include "core/ingest/fit_curve.h"
#include "core/ingest/fit_sheet.h"
#include "core/ingest/ingest_shape.h"
#include "core/ingest/mesh_check.h"
#include "tests/core/ingest/ingest_builders.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;

TEST(MeshCheck, TellsClosedFromOpenAndUnusableMeshes) {
  const MeshCheck box = check_mesh(box_mesh({0, 0, 0}, {1, 1, 1}));
  EXPECT_TRUE(box.is_closed_manifold());
  EXPECT_NEAR(box.area, 6.0, 1e-12);
  TriangleMesh open = box_mesh({0, 0, 0}, {1, 1, 1});
  open.faces.pop_back();
  EXPECT_FALSE(check_mesh(open).is_closed_manifold());
  EXPECT_EQ(check_mesh(open).border_edges, 3u);
  EXPECT_FALSE(unusable_reason(check_mesh(open)));

  EXPECT_EQ(*unusable_reason(check_mesh(TriangleMesh{})), "has no vertices");
  TriangleMesh points;
  points.vertices = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_NE(unusable_reason(check_mesh(points))->find("no faces"), std::string::npos);
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.faces = {{0, 1, 2}};
  EXPECT_NE(unusable_reason(check_mesh(flat))->find("degenerate"), std::string::npos);
  TriangleMesh nan = box_mesh({0, 0, 0}, {1, 1, 1});
  nan.vertices[3].x() = std::nan("");
  EXPECT_NE(unusable_reason(check_mesh(nan))->find("non-finite"), std::string::npos);
  TriangleMesh dangling = box_mesh({0, 0, 0}, {1, 1, 1});
  dangling.faces.push_back({0, 1, 42});
  EXPECT_NE(unusable_reason(check_mesh(dangling))->find("missing vertex"), std::string::npos);
}

TEST(CurvePath, SkeletonOfATubeRunsItsLengthAndOfARingIsALoop) {
  const TriangleMesh rod = rod_mesh({0, 0, 0}, {0, 0, 0.5}, 0.02);
  const auto path = skeleton_path(skeletonize(rod));
  ASSERT_TRUE(path);
  EXPECT_FALSE(path->closed);
  EXPECT_GT(path_length(*path), 0.35);  // contracted about one radius short at each end
  CurvePath extended = *path;
  extend_path_ends(extended, sample_surface(rod, 400));
  EXPECT_NEAR(path_length(extended), 0.5, 0.02);  // lengthened back to the caps

  const auto loop = skeleton_path(skeletonize(torus_mesh({0, 0, 0.4}, 0.3, 0.02)));
  ASSERT_TRUE(loop);
  EXPECT_TRUE(loop->closed);
  EXPECT_NEAR(path_length(*loop), 2 * std::numbers::pi * 0.3, 0.15);
  EXPECT_LT(loop->points.front().z(), 0.12);  // starts at the lowest point
}

TEST(CurvePath, CoarseBoxesContractToAPointSoThePrincipalAxisPathTakesOver) {
  const TriangleMesh leg = box_mesh({0, 0, 0}, {0.036, 0.036, 0.5});
  const auto skeleton_route = skeleton_path(skeletonize(leg));
  EXPECT_TRUE(!skeleton_route || path_length(*skeleton_route) < 0.25);  // why the fallback exists
  const CurvePath axis = principal_axis_path(sample_surface(leg, 400));
  EXPECT_NEAR(path_length(axis), 0.5, 0.01);
  EXPECT_NEAR(axis.points.front().z(), 0.0, 1e-3);
  EXPECT_THROW((void)skeletonize(TriangleMesh{}), InvalidInput);
  TriangleMesh open = leg;
  open.faces.pop_back();
  EXPECT_THROW((void)skeletonize(open), InvalidInput);
}

TEST(ClassifyPart, TubesAndBarsAreCurvesAndPlatesAreSheets) {
  IngestOptions o;
  const auto kind_of = [&](TriangleMesh mesh) { return ingest_shape("one", {named("p", std::move(mesh))}, o).parts.front(); };
  EXPECT_EQ(kind_of(rod_mesh({0, 0, 0}, {0.4, 0.1, 0.3}, 0.015)).kind, PartKind::Curve);
  EXPECT_EQ(kind_of(box_mesh({0, 0, 0}, {0.036, 0.036, 0.5})).kind, PartKind::Curve);
  EXPECT_EQ(kind_of(box_mesh({0, 0, 0}, {0.7, 0.07, 0.13})).kind, PartKind::Curve);  // the authors' flat bars: aspect 1.9
  EXPECT_EQ(kind_of(ring_mesh({0, 0, 0.4}, 0.3, 0.02)).kind, PartKind::Curve);       // a rim is a bent tube, not a disc
  const PartReport torus = kind_of(torus_mesh({0, 0, 0.4}, 0.3, 0.02));
  EXPECT_EQ(torus.kind, PartKind::Curve);
  EXPECT_EQ(torus.path, PathMethod::SkeletonLoop);
  const PartReport plate = kind_of(slab_mesh({0, 0, 0.5}, {0.5, 0, 0}, {0, 0.45, 0}, 0.03));
  EXPECT_EQ(plate.kind, PartKind::Sheet);
  EXPECT_GT(plate.measure.aspect, 10.0);
  EXPECT_EQ(kind_of(box_mesh({0, 0, 0}, {0.6, 0.4, 0.05})).kind, PartKind::Sheet);
  EXPECT_EQ(kind_of(slab_mesh({0, 0, 0.5}, {0.4, 0, 0}, {0, 0, 0.08}, 0.015)).kind, PartKind::Sheet);  // a back slat
  // The threshold is the documented option.
  o.classify.sheet_aspect = 20.0;
  EXPECT_EQ(kind_of(box_mesh({0, 0, 0}, {0.6, 0.4, 0.05})).kind, PartKind::Curve);
}

TEST(FitCurve, ReproducesALineAndACircleWithThirtyControls) {
  CurvePath line{{{0, 0, 0}, {0.3, 0, 0.4}, {0.6, 0, 0.8}}, false};
  const BSplineCurve c = fit_curve(line);
  EXPECT_EQ(c.control_count(), 30u);
  EXPECT_LT((c.point(0) - Vec3(0, 0, 0)).norm(), 1e-3);  // the smoothing pulls the ends by < 0.1 mm
  EXPECT_LT((c.point(1) - Vec3(0.6, 0, 0.8)).norm(), 1e-3);
  EXPECT_LT((c.point(0.5) - Vec3(0.3, 0, 0.4)).norm(), 1e-6);
  EXPECT_NEAR(c.length(), 1.0, 1e-3);

  CurvePath circle;
  circle.closed = true;
  for (int k = 0; k <= 64; ++k)
    circle.points.emplace_back(std::cos(k * std::numbers::pi / 32), std::sin(k * std::numbers::pi / 32), 0);
  const BSplineCurve ring = fit_curve(circle, {.controls = 24});
  EXPECT_LT((ring.point(0) - ring.point(1)).norm(), 1e-12);
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(ring.point(k / 20.0).norm(), 1.0, 2e-3);
  EXPECT_THROW((void)fit_curve(CurvePath{{{1, 1, 1}, {1, 1, 1}}, false}), InvalidInput);
  EXPECT_THROW((void)fit_curve(line, {.controls = 3}), InvalidInput);
}

TEST(FitSheet, FindsTheMidSurfaceOfAPlateAndItsOutline) {
  const TriangleMesh plate = slab_mesh({-0.3, -0.2, 0.5}, {0.6, 0, 0}, {0, 0.4, 0}, 0.04);
  const BSplineSheet s = fit_sheet(sample_surface(plate, 800), {.control_spacing = 0.12});
  EXPECT_EQ(s.count_u(), 5u);                                       // 0.6 m / 0.12 m
  EXPECT_EQ(s.count_v(), 4u);                                       // 0.4 / 0.12 = 3.3, at least 4
  for (const Vec3& p : s.sample(6)) EXPECT_NEAR(p.z(), 0.5, 4e-3);  // the middle of the 4 cm plate's faces
  // u runs along the longer side; the corners sit at the plate's corners.
  const Vec3 corners[4] = {s.point(0, 0), s.point(1, 0), s.point(1, 1), s.point(0, 1)};
  double x_span = 0, y_span = 0;
  for (const Vec3& c : corners) {
    x_span = std::max(x_span, std::abs(c.x()));
    y_span = std::max(y_span, std::abs(c.y()));
  }
  EXPECT_NEAR(x_span, 0.3, 0.03);
  EXPECT_NEAR(y_span, 0.2, 0.03);
  EXPECT_GT(std::abs((s.point(1, 0.5) - s.point(0, 0.5)).x()), 0.5);
  EXPECT_THROW((void)fit_sheet({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}), InvalidInput);
}

TEST(FitSheet, UprightFrameClimbsWithVWhateverThePanelsAspect) {
  // Vertical panels in the x = 0 plane, one wider than tall and one taller than wide: with
  // Frame::Upright v climbs on both (v = 1 at the top edge) and u runs across along +y; with
  // Frame::Longest (the default) u follows the longer side.
  for (const double height : {0.4, 0.8}) {
    const TriangleMesh panel = slab_mesh({0, -0.3, 0.1}, {0, 0.6, 0}, {0, 0, height}, 0.03);
    const std::vector<Vec3> samples = sample_surface(panel, 800);
    FitSheetOptions upright{.control_spacing = 0.12};
    upright.frame = FitSheetOptions::Frame::Upright;
    const BSplineSheet s = fit_sheet(samples, upright);
    const Vec3 du = s.point(1, 0.5) - s.point(0, 0.5), dv = s.point(0.5, 1) - s.point(0.5, 0);
    EXPECT_NEAR(du.y(), 0.6, 0.05) << "height " << height;
    EXPECT_NEAR(dv.z(), height, 0.05) << "height " << height;
    const BSplineSheet l = fit_sheet(samples, {.control_spacing = 0.12});
    const Vec3 lu = l.point(1, 0.5) - l.point(0, 0.5);
    EXPECT_NEAR(lu.norm(), std::max(0.6, height), 0.05) << "height " << height;
  }
}

TEST(FitSheet, ASquarePlateGetsItsSidesAsAxesNotArbitraryPrincipalOnes) {
  // A square's principal axes are arbitrary (equal extents); the smallest box of its outline is
  // not: turned 30° about z, the fitted u and v run along its sides and its corners are the square's.
  const double a = std::numbers::pi / 6;
  const Vec3 side_u = 0.5 * Vec3(std::cos(a), std::sin(a), 0), side_v = 0.5 * Vec3(-std::sin(a), std::cos(a), 0);
  const TriangleMesh plate = slab_mesh(Vec3(0, 0, 0.7) - 0.5 * (side_u + side_v), side_u, side_v, 0.03);
  const BSplineSheet s = fit_sheet(sample_surface(plate, 1200), {.control_spacing = 0.12});
  const Vec3 du = s.point(1, 0.5) - s.point(0, 0.5);
  const double angle = std::fmod(std::atan2(du.y(), du.x()) + 2 * std::numbers::pi, std::numbers::pi / 2);
  EXPECT_NEAR(angle, a, 0.02);
  for (const double u : {0.0, 1.0})
    for (const double v : {0.0, 1.0}) EXPECT_NEAR((s.point(u, v) - Vec3(0, 0, 0.7)).head<2>().norm(), 0.5 / std::sqrt(2.0), 0.02);
}

TEST(FitSheet, AHalfTurnedPlateGetsTheSameWorldDirectionsAsItsUnturnedSelf) {
  // A 180° turn about z of a plate symmetric under it (a table top, a trestle's panel) leaves its
  // mesh the same surface, so the fit cannot see the turn: the turned plate, modelled with its own
  // u and v pointing along −x / −y as the generator's turned shapes are, gets the sheet of the
  // unturned one, u and v each along the positive side of their largest world component.
  struct Plate {
    Vec3 origin, du, dv;
  };
  const Plate plates[2] = {{{-0.4, -0.25, 0.74}, {0.8, 0, 0}, {0, 0.5, 0}},  // a horizontal top
                           {{0.6, -0.3, 0.04}, {0, 0.6, 0}, {0, 0, 0.5}}};   // an upright panel, u across
  for (const Plate& p : plates) {
    const Vec3 centre = p.origin + 0.5 * (p.du + p.dv);
    const Vec3 turned_centre(-centre.x(), -centre.y(), centre.z());
    const Vec3 tdu(-p.du.x(), -p.du.y(), p.du.z()), tdv(-p.dv.x(), -p.dv.y(), p.dv.z());
    const BSplineSheet s = fit_sheet(sample_surface(slab_mesh(p.origin, p.du, p.dv, 0.03), 1000), {.control_spacing = 0.12});
    const BSplineSheet t =
        fit_sheet(sample_surface(slab_mesh(turned_centre - 0.5 * (tdu + tdv), tdu, tdv, 0.03), 1000), {.control_spacing = 0.12});
    ASSERT_EQ(s.count_u(), t.count_u());
    ASSERT_EQ(s.count_v(), t.count_v());
    for (const BSplineSheet* f : {&s, &t}) {
      const Vec3 du = f->point(1, 0.5) - f->point(0, 0.5), dv = f->point(0.5, 1) - f->point(0.5, 0);
      EXPECT_NEAR(du.norm(), p.du.norm(), 0.05);  // u along the longer side
      EXPECT_GT(du.normalized().dot(p.du.normalized()), 0.99);
      EXPECT_GT(dv.normalized().dot(p.dv.normalized()), 0.99);
    }
    // The same corners up to the turn of the plate's position: the turn is a translation here.
    for (const double u : {0.0, 1.0})
      for (const double v : {0.0, 1.0})
        EXPECT_NEAR(((s.point(u, v) - centre) - (t.point(u, v) - turned_centre)).norm(), 0.0, 0.02) << u << " " << v;
  }
}

TEST(FitSheet, OffCentreSheetsPointAwayFromTheShapeSoTheirFramesTurnWithIt) {
  // Two wings either side of a body at the origin, and their shape turned 180° about z: with
  // outward_from the shape's centre, each wing's span axis points from root to tip (away from the
  // centre), on both sides and in both turns; the chord axis (the wings' centres are 4 cm ahead of
  // the centre, above the 2 cm threshold) points forward, and turns with the shape. A top centred
  // on the shape keeps its world signs (+x, +y) whichever way the shape faces.
  FitSheetOptions options{.control_spacing = 0.12};
  options.outward_from = Vec3(0, 0, 0.5);
  options.outward_min = 0.02;
  for (const double turn : {1.0, -1.0}) {
    for (const double side : {1.0, -1.0}) {
      // Span 0.9 m along ±y from y = ±0.1, chord 0.4 m along x around x = 0.04, 3 cm thick.
      const Vec3 root(turn * (0.04 - 0.2), turn * side * 0.1, 0.5);
      const TriangleMesh wing = slab_mesh(root, Vec3(0, turn * side * 0.9, 0), Vec3(turn * 0.4, 0, 0), 0.03);
      const BSplineSheet s = fit_sheet(sample_surface(wing, 1000), options);
      const Vec3 du = s.point(1, 0.5) - s.point(0, 0.5), dv = s.point(0.5, 1) - s.point(0.5, 0);
      EXPECT_GT(du.y() * turn * side, 0.8) << "turn " << turn << " side " << side;  // root to tip
      EXPECT_GT(dv.x() * turn, 0.35) << "turn " << turn << " side " << side;        // forward, turning with the shape
      const BSplineSheet w = fit_sheet(sample_surface(wing, 1000), {.control_spacing = 0.12});
      const Vec3 wu = w.point(1, 0.5) - w.point(0, 0.5);
      EXPECT_GT(wu.y(), 0.8) << "world signs: +y whatever the side";
    }
    const TriangleMesh top =
        slab_mesh(Vec3(-turn * 0.4, -turn * 0.25, 0.5), Vec3(turn * 0.8, 0, 0), Vec3(0, turn * 0.5, 0), 0.03);
    const BSplineSheet t = fit_sheet(sample_surface(top, 1000), options);
    EXPECT_GT((t.point(1, 0.5) - t.point(0, 0.5)).x(), 0.75) << "turn " << turn;
    EXPECT_GT((t.point(0.5, 1) - t.point(0.5, 0)).y(), 0.45) << "turn " << turn;
  }
}

TEST(MeshProximity, ClosestPointsAndInsideTests) {
  const MeshProximity box(box_mesh({0, 0, 0}, {1, 1, 1}));
  const ClosestPoint c = box.closest({0.5, 0.5, 1.5});
  EXPECT_NEAR(c.distance, 0.5, 1e-12);
  EXPECT_NEAR(c.point.z(), 1.0, 1e-12);
  EXPECT_TRUE(box.contains({0.5, 0.5, 0.5}));
  EXPECT_TRUE(box.contains({0.5, 0.5, 0.999}));
  EXPECT_FALSE(box.contains({0.5, 0.5, 1.001}));
  EXPECT_FALSE(box.contains({2, 0.5, 0.5}));
  EXPECT_THROW(MeshProximity(TriangleMesh{}), InvalidInput);
}

TEST(DetectContacts, TouchingPartsGetContactsAtTheirJointAndApartPartsNone) {
  const IngestResult r = ingest_shape("table", small_table());
  const StructureGraph& g = r.graph;
  ASSERT_EQ(g.contacts.size(), 4u);  // each leg on the top; the legs do not touch each other
  for (const Contact& c : g.contacts) {
    EXPECT_EQ(g.parts[c.a].name, "top");
    EXPECT_EQ(c.kind, ContactKind::Point);
    const Part& leg = g.parts[c.b];
    // Closest points on both abstractions: the leg's top end and the sheet right above it.
    EXPECT_GT(leg.point(c.middle_b().u, 0).z(), 0.65);
    EXPECT_LT((g.parts[c.a].point(c.middle_a().u, c.middle_a().v) - leg.point(c.middle_b().u, 0)).norm(), 0.05);
  }
  // A runner touching a seat at both of its ends: two contacts between one pair.
  const BSplineCurve runner = polyline_curve({{0.2, -0.2, 0.45}, {0.2, -0.22, 0}, {0.2, 0.22, 0}, {0.2, 0.2, 0.45}}, 10);
  const IngestResult sled = ingest_shape("sled", {named("seat", slab_mesh({-0.25, -0.25, 0.45}, {0.5, 0, 0}, {0, 0.5, 0}, 0.03)),
                                                  named("runner", tube_mesh(runner, {.radius = 0.015}))});
  EXPECT_EQ(sled.graph.contacts.size(), 2u);
  // A panel standing on a seat: a sheet–sheet seam is a LINE contact along the edge.
  const IngestResult chair =
      ingest_shape("panel", {named("seat", slab_mesh({-0.25, -0.25, 0.45}, {0.5, 0, 0}, {0, 0.5, 0}, 0.03)),
                             named("back", slab_mesh({-0.24, 0.22, 0.45}, {0.48, 0, 0}, {0, 0, 0.4}, 0.02))});
  ASSERT_EQ(chair.graph.contacts.size(), 1u);
  EXPECT_EQ(chair.graph.contacts[ContactId(0)].kind, ContactKind::Line);
  EXPECT_EQ(chair.graph.contacts[ContactId(0)].coords_a.size(), 5u);
}

TEST(DetectContacts, ToleranceIsRelativeToTheShapeSize) {
  std::vector<PartMesh> parts = {named("a", box_mesh({0, 0, 0}, {0.1, 0.1, 1})),
                                 named("b", box_mesh({0.104, 0, 0}, {0.2, 0.1, 1}))};
  IngestOptions o;
  o.allow_disconnected = true;
  EXPECT_EQ(ingest_shape("gap", parts, o).graph.contacts.size(), 1u);  // 4 mm gap < 0.005 × 1.02 m
  o.contacts.tolerance = 0.002;
  const IngestResult apart = ingest_shape("gap", parts, o);
  EXPECT_TRUE(apart.graph.contacts.empty());
  ASSERT_EQ(apart.issues.size(), 1u);  // the second piece is named
  EXPECT_NE(apart.issues[0].text().find("'b'"), std::string::npos);
}

std::vector<std::string> contact_names(const StructureGraph& g) {
  std::vector<std::string> out;
  for (const Contact& c : g.contacts) out.push_back(g.parts[c.a].name + ":" + g.parts[c.b].name);
  return out;
}

const ContactPlace* place_of(const IngestResult& r, const std::string& a, const std::string& b) {
  for (const ContactPlace& p : r.contact_places)
    if (std::minmax(r.graph.parts[p.a].name, r.graph.parts[p.b].name) == std::minmax(a, b)) return &p;
  return nullptr;
}

TEST(DetectContacts, ThinTubesBrushingInsideAThickerTubeAreJoinedThroughItButCrossingOnesTouch) {
  // Two thin rods (1 cm radius, of different lengths: no symmetry group) run into a 5 cm post
  // from one side, converging, and end at its axis 2.1 cm above one another: there they pass 1 mm
  // apart, and they come within the tolerance (≈ 0.005 × 0.98 m = 4.9 mm) up to 7 cm from the
  // axis, so the touching place straddles the post's surface with its centre inside the post.
  const auto joint = [](double upper_z, bool with_post) {
    std::vector<PartMesh> parts = {named("left", rod_mesh({0.5, 0, 0.4}, {0, 0, 0.4}, 0.01)),
                                   named("right", rod_mesh({0.35, 0, upper_z + 0.35 * 0.056}, {0, 0, upper_z}, 0.01))};
    if (with_post) parts.push_back(named("post", rod_mesh({0, 0, 0}, {0, 0, 0.8}, 0.05)));
    IngestOptions o;
    o.allow_disconnected = true;
    o.contacts.drop_implied = true;
    return ingest_shape("joint", parts, o);
  };
  const IngestResult brushing = joint(0.421, true);
  EXPECT_EQ(contact_names(brushing.graph), (std::vector<std::string>{"left:post", "right:post"}));
  const ContactPlace* implied = place_of(brushing, "left", "right");
  ASSERT_NE(implied, nullptr);
  EXPECT_EQ(implied->verdict, PlaceVerdict::Implied);
  ASSERT_TRUE(implied->via.has_value());
  EXPECT_EQ(brushing.graph.parts[*implied->via].name, "post");
  EXPECT_LE(implied->reach_via, 1.0);  // the joint lies inside the post's tube
  IngestOptions keep;
  keep.contacts.drop_implied = false;
  EXPECT_EQ(ingest_shape("joint",
                         {named("left", rod_mesh({0.5, 0, 0.4}, {0, 0, 0.4}, 0.01)),
                          named("right", rod_mesh({0.35, 0, 0.421 + 0.35 * 0.056}, {0, 0, 0.421}, 0.01)),
                          named("post", rod_mesh({0, 0, 0}, {0, 0, 0.8}, 0.05))},
                         keep)
                .graph.contacts.size(),
            3u);
  // The right rod 1 cm above the left one: they overlap by a centimetre (a crank through the
  // seat tube at the bottom bracket), a joint of their own.
  const IngestResult crossing = joint(0.41, true);
  EXPECT_EQ(contact_names(crossing.graph), (std::vector<std::string>{"left:right", "left:post", "right:post"}));
  EXPECT_EQ(place_of(crossing, "left", "right")->verdict, PlaceVerdict::Contact);
  // Without the post the near miss is the rods' only joint, and kept.
  const IngestResult alone = joint(0.421, false);
  EXPECT_EQ(contact_names(alone.graph), (std::vector<std::string>{"left:right"}));

  // Three tubes as thick as each other meeting at one corner (of different lengths, so no
  // symmetry group): every touch is a contact.
  const std::vector<PartMesh> corner = {named("x", rod_mesh({0, 0, 0.5}, {0.6, 0, 0.5}, 0.02)),
                                        named("y", rod_mesh({0, 0, 0.5}, {0, 0.45, 0.5}, 0.02)),
                                        named("z", rod_mesh({0, 0, 0.5}, {0, 0, 1.25}, 0.02))};
  EXPECT_EQ(contact_names(ingest_shape("corner", corner).graph), (std::vector<std::string>{"x:y", "x:z", "y:z"}));
}

TEST(DetectContacts, ThreeEqualTubesMeetingOnlyEachOtherStayConnected) {
  // A tripod: three equal legs from one apex, 120° apart (a rotation group), touching nothing else.
  std::vector<PartMesh> tripod;
  for (int k = 0; k < 3; ++k) {
    const double a = 0.2 + 2 * std::numbers::pi * k / 3;
    tripod.push_back(named("leg" + std::to_string(k), rod_mesh({0, 0, 1.0}, {0.4 * std::cos(a), 0.4 * std::sin(a), 0}, 0.02)));
  }
  const IngestResult r = ingest_shape("tripod", tripod);  // throws when not connected
  ASSERT_EQ(r.graph.groups.size(), 1u);
  EXPECT_EQ(r.graph.groups[GroupId(0)].members.size(), 3u);
  EXPECT_EQ(contact_names(r.graph), (std::vector<std::string>{"leg0:leg1", "leg0:leg2", "leg1:leg2"}));
  EXPECT_EQ(r.graph.connected_components().size(), 1u);
  // On a post, the same legs are joined through it (drop_sibling_joints).
  tripod.push_back(named("post", rod_mesh({0, 0, 1.0}, {0, 0, 1.4}, 0.03)));
  EXPECT_EQ(contact_names(ingest_shape("stand", tripod).graph),
            (std::vector<std::string>{"leg0:post", "leg1:post", "leg2:post"}));
}

std::vector<std::string> group_names(const StructureGraph& g, const SymmetryGroup& grp) {
  std::vector<std::string> out;
  for (PartId p : grp.members) out.push_back(g.parts[p].name);
  return out;
}

TEST(DetectGroups, RectangleLegsPairAcrossTheMirrorPlaneAndSquareOnesRotate) {
  const IngestResult r = ingest_shape("table", small_table());
  ASSERT_EQ(r.graph.groups.size(), 2u);
  for (const SymmetryGroup& g : r.graph.groups) {
    EXPECT_EQ(g.kind, SymmetryKind::Reflection);
    EXPECT_NEAR(std::abs(g.generator.normal.x()), 1.0, 1e-3);  // left ↔ right: front pair and back pair
  }
  EXPECT_EQ(group_names(r.graph, r.graph.groups[GroupId(0)]), (std::vector<std::string>{"leg_fl", "leg_fr"}));

  std::vector<PartMesh> square = {named("top", slab_mesh({-0.3, -0.3, 0.7}, {0.6, 0, 0}, {0, 0.6, 0}, 0.04))};
  for (int k = 0; k < 4; ++k) {
    const double a = std::numbers::pi / 4 + k * std::numbers::pi / 2;
    square.push_back(named("leg" + std::to_string(k), rod_mesh({0.35 * std::cos(a), 0.35 * std::sin(a), 0},
                                                               {0.35 * std::cos(a), 0.35 * std::sin(a), 0.7}, 0.02)));
  }
  const IngestResult sq = ingest_shape("square", square);
  ASSERT_EQ(sq.graph.groups.size(), 1u);
  EXPECT_EQ(sq.graph.groups[GroupId(0)].kind, SymmetryKind::Rotation);
  EXPECT_EQ(sq.graph.groups[GroupId(0)].members.size(), 4u);
  EXPECT_NEAR(sq.graph.groups[GroupId(0)].generator.axis.z(), 1.0, 1e-3);
}

TEST(DetectGroups, StarFeetRotateAndARowOfBarsTranslates) {
  // Five feet around a post.
  std::vector<PartMesh> star = {named("post", rod_mesh({0, 0, 0.1}, {0, 0, 0.5}, 0.03))};
  for (int k = 0; k < 5; ++k) {
    const double a = 0.3 + 2 * std::numbers::pi * k / 5;
    star.push_back(named("foot" + std::to_string(k), rod_mesh({0, 0, 0.1}, {0.3 * std::cos(a), 0.3 * std::sin(a), 0.02}, 0.015)));
  }
  const IngestResult s = ingest_shape("star", star);
  ASSERT_EQ(s.graph.groups.size(), 1u);
  EXPECT_EQ(s.graph.groups[GroupId(0)].kind, SymmetryKind::Rotation);
  EXPECT_EQ(s.graph.groups[GroupId(0)].members.size(), 5u);
  EXPECT_EQ(s.graph.contacts.size(), 5u);  // feet brushing each other at the post are not contacts

  // Four vertical bars between a seat and a rail, across the mirror plane x = 0.
  std::vector<PartMesh> back = {named("seat", slab_mesh({-0.25, -0.25, 0.45}, {0.5, 0, 0}, {0, 0.5, 0}, 0.03)),
                                named("rail", rod_mesh({-0.25, 0.2, 0.9}, {0.25, 0.2, 0.9}, 0.015))};
  for (int k = 0; k < 4; ++k) {
    const double x = -0.18 + 0.12 * k;
    back.push_back(named("bar" + std::to_string(k), rod_mesh({x, 0.2, 0.45}, {x, 0.2, 0.9}, 0.008)));
  }
  const IngestResult b = ingest_shape("back", back);
  ASSERT_EQ(b.graph.groups.size(), 1u);
  EXPECT_EQ(b.graph.groups[GroupId(0)].kind, SymmetryKind::Translation);
  EXPECT_EQ(group_names(b.graph, b.graph.groups[GroupId(0)]), (std::vector<std::string>{"bar0", "bar1", "bar2", "bar3"}));
  EXPECT_NEAR(b.graph.groups[GroupId(0)].generator.translation.norm(), 0.12, 2e-3);
}

TEST(DetectGroups, MirroredButDifferentPartsStayUngrouped) {
  // Two legs of different lengths are not a pair.
  const IngestResult r = ingest_shape("odd", {named("top", slab_mesh({-0.4, -0.25, 0.7}, {0.8, 0, 0}, {0, 0.5, 0}, 0.04)),
                                              named("long", rod_mesh({0.3, 0, 0}, {0.3, 0, 0.7}, 0.02)),
                                              named("short", rod_mesh({-0.3, 0, 0.35}, {-0.3, 0, 0.7}, 0.02))});
  EXPECT_TRUE(r.graph.groups.empty());
}

TEST(DetectGroups, EqualWheelsOneBehindTheOtherAreNoMirrorPairOffTheMirrorPlane) {
  // A cart: two equal wheels (each a rim and an inner ring) one behind the other along x, a beam
  // along their bottoms, and three pairs of struts mirrored across y = 0, the cart's mirror plane.
  // Across x = 0 the wheels mirror each other, but each mirrors onto itself too: a translated copy.
  std::vector<PartMesh> cart;
  for (const double x : {-0.5, 0.5}) {
    const std::string side = x < 0 ? "rear" : "front";
    cart.push_back(named(side + "_rim", ring_mesh({x, 0, 0.3}, 0.3, 0.02)));
    cart.push_back(named(side + "_ring", ring_mesh({x, 0, 0.3}, 0.26, 0.015)));
  }
  cart.push_back(named("beam", rod_mesh({-0.5, 0, 0}, {0.5, 0, 0}, 0.02)));
  const std::array<std::array<Vec3, 2>, 3> struts{{{Vec3(0, 0, 0), Vec3(0.1, 0.3, 0.2)},
                                                   {Vec3(-0.2, 0, 0), Vec3(-0.25, 0.25, -0.1)},
                                                   {Vec3(0.25, 0, 0), Vec3(0.3, 0.2, 0.25)}}};
  for (std::size_t k = 0; k < struts.size(); ++k)
    for (const double s : {1.0, -1.0})
      cart.push_back(named("strut" + std::to_string(k) + (s > 0 ? "_left" : "_right"),
                           rod_mesh(struts[k][0], struts[k][1].cwiseProduct(Vec3(1, s, 1)), 0.012)));
  IngestOptions options;
  options.allow_disconnected = true;  // the inner rings touch nothing
  const IngestResult r = ingest_shape("cart", cart, options);
  std::string found;
  for (const SymmetryGroup& g : r.graph.groups)
    found += fmt::format("{} {{{}}} ", to_string(g.kind), fmt::join(group_names(r.graph, g), ", "));
  ASSERT_EQ(r.graph.groups.size(), 3u) << found;
  for (const SymmetryGroup& g : r.graph.groups) {
    EXPECT_EQ(g.kind, SymmetryKind::Reflection);
    EXPECT_NEAR(std::abs(g.generator.normal.y()), 1.0, 1e-3);  // the struts, left ↔ right
  }
  // The earlier rule pairs the wheels across x = 0 as well (rims and rings, two pairs on one plane).
  options.groups.drop_translated_pairs = false;
  const IngestResult old = ingest_shape("cart", cart, options);
  EXPECT_EQ(old.graph.groups.size(), 5u);
}

}  // namespace
}  // namespace topomorph
