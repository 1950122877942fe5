// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/render: camera, part surfaces, palette, shape drawing and the picture layouts, on
// their draw lists (no canvas involved).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "core/common/errors.h"
#include "core/render/camera.h"
#include "core/render/palette.h"
#include "core/render/part_surface.h"
#include "core/render/pictures.h"
#include "core/render/shape_drawing.h"
#include "core/synthetic/collection.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::simple_chair;
using testing::simple_table;

double colour_distance(const Rgb& a, const Rgb& b) {
  return std::sqrt(std::pow(a.r - b.r, 2) + std::pow(a.g - b.g, 2) + std::pow(a.b - b.b, 2));
}

Eigen::AlignedBox2d extent_of(const ShapeDrawing& d) {
  Eigen::AlignedBox2d box;
  for (const auto& t : d.triangles)
    for (const auto& p : t.points) box.extend(p);
  return box;
}

TEST(Camera, ParsesEveryViewName) {
  for (const View v : {View::Iso, View::Front, View::Side, View::Top}) EXPECT_EQ(parse_view(to_string(v)), v);
  EXPECT_FALSE(parse_view("back").has_value());
}

TEST(Camera, FitsPointsInsideTheViewportWithItsMargin) {
  const std::vector<Vec3> corners = box_corners(Box3(Vec3(-1, -0.5, 0), Vec3(1, 0.5, 3)));
  const Viewport viewport{100, 50, 400, 200};
  for (const View v : {View::Iso, View::Front, View::Side, View::Top}) {
    const Camera camera(v, corners, viewport, 0.1);
    Eigen::AlignedBox2d box;
    for (const auto& c : corners) box.extend(Vec2(camera.project(c).head<2>()));
    const double pad = 0.1 * 200;
    EXPECT_GE(box.min().x(), 100 + pad - 1e-9) << to_string(v);
    EXPECT_LE(box.max().x(), 500 - pad + 1e-9) << to_string(v);
    EXPECT_GE(box.min().y(), 50 + pad - 1e-9) << to_string(v);
    EXPECT_LE(box.max().y(), 250 - pad + 1e-9) << to_string(v);
    // Touches the inner rectangle on at least one axis, centred on both.
    const bool fills_x = std::abs(box.sizes().x() - (400 - 2 * pad)) < 1e-6;
    const bool fills_y = std::abs(box.sizes().y() - (200 - 2 * pad)) < 1e-6;
    EXPECT_TRUE(fills_x || fills_y) << to_string(v);
    EXPECT_NEAR(box.center().x(), 300, 1e-6);
    EXPECT_NEAR(box.center().y(), 150, 1e-6);
  }
}

TEST(Camera, FrontViewPutsUpAtTheTopAndNearerPointsDeeper) {
  const std::vector<Vec3> points{Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 0)};
  const Camera camera(View::Front, points, Viewport{0, 0, 100, 100});
  EXPECT_LT(camera.project(Vec3(0, 0, 1)).y(), camera.project(Vec3(0, 0, 0)).y());   // z up = screen up
  EXPECT_GT(camera.project(Vec3(1, 0, 0)).x(), camera.project(Vec3(0, 0, 0)).x());   // x right
  EXPECT_GT(camera.project(Vec3(0, -1, 0)).z(), camera.project(Vec3(0, 1, 0)).z());  // −y faces the viewer
  const Camera iso(View::Iso, points, Viewport{0, 0, 100, 100});
  EXPECT_NEAR(iso.rotation().determinant(), 1.0, 1e-12);  // a rotation: pictures are never mirrored
  EXPECT_GT(iso.towards_viewer().z(), 0.0);
}

TEST(Camera, RejectsAnEmptyViewport) {
  EXPECT_THROW((void)Camera(View::Iso, {Vec3::Zero()}, Viewport{0, 0, 0, 10}), InvalidInput);
}

TEST(PartSurface, TubeSurroundsTheCurveAtItsRadius) {
  Part part;
  part.name = "leg";
  part.geometry = testing::line_curve(Vec3(0, 0, 0), Vec3(0, 0, 1));
  const TriangleMesh mesh = part_surface(part, {.tube_radius = 0.05, .tube_sides = 8, .curve_segments = 10});
  EXPECT_EQ(mesh.vertices.size(), 11u * 8u + 2u);
  EXPECT_EQ(mesh.faces.size(), 10u * 8u * 2u + 2u * 8u);
  for (std::size_t v = 0; v < 88; ++v) EXPECT_NEAR(Vec2(mesh.vertices[v].head<2>()).norm(), 0.05, 1e-9);
  // Closed and consistently oriented: the enclosed volume is a prism's, close to π r² h.
  EXPECT_NEAR(std::abs(mesh.signed_volume()), 8 * 0.5 * 0.05 * 0.05 * std::sin(2 * M_PI / 8), 1e-6);
}

TEST(PartSurface, PlateCoversTheSheetAndMeshesWin) {
  Part sheet;
  sheet.name = "seat";
  sheet.geometry = testing::flat_sheet(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0));
  const TriangleMesh plate = part_surface(sheet, {.sheet_samples = 5});
  EXPECT_EQ(plate.vertices.size(), 25u);
  EXPECT_EQ(plate.faces.size(), 32u);
  EXPECT_NEAR(plate.area(), 2.0, 1e-9);
  sheet.mesh = TriangleMesh{.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, .faces = {{0, 1, 2}}};
  EXPECT_EQ(part_surface(sheet).faces.size(), 1u);
  EXPECT_EQ(part_surface(sheet, {.use_meshes = false, .sheet_samples = 5}).faces.size(), 32u);
  EXPECT_THROW((void)part_surface(sheet, {.tube_sides = 2}), InvalidInput);
}

TEST(Palette, TwentyColoursAreDistinctAndNeverGrey) {
  for (std::size_t i = 0; i < 20; ++i) {
    const Rgb a = palette_colour(i);
    EXPECT_EQ(a, palette_colour(i));  // deterministic
    EXPECT_GT(colour_distance(a, kUnmatchedGrey), 0.2) << i;
    for (std::size_t j = 0; j < i; ++j) EXPECT_GT(colour_distance(a, palette_colour(j)), 0.08) << i << " vs " << j;
    if (i > 0) {
      EXPECT_GT(colour_distance(a, palette_colour(i - 1)), 0.3) << i;  // neighbours clearly apart
    }
  }
}

TEST(Palette, MatchesShareOneColourOnBothSidesAndUnmatchedAreGrey) {
  const StructureGraph chair = simple_chair();
  const StructureGraph table = simple_table();
  // A split: source part 0 onto target parts 0 and 1; a 1 → 1 match; everything else unmatched.
  Correspondence c;
  c.matches.push_back({.source = {PartId(0)}, .target = {PartId(0)}});
  c.matches.push_back({.source = {PartId(0)}, .target = {PartId(1)}});
  c.matches.push_back({.source = {PartId(2)}, .target = {PartId(3)}});
  const CorrespondenceColours colours = correspondence_colours(c, chair, table);
  ASSERT_EQ(colours.matches.size(), 2u);  // the split's two pieces joined
  EXPECT_EQ(colours.source[PartId(0)], colours.target[PartId(0)]);
  EXPECT_EQ(colours.target[PartId(0)], colours.target[PartId(1)]);
  EXPECT_EQ(colours.source[PartId(2)], colours.target[PartId(3)]);
  EXPECT_NE(colours.source[PartId(0)], colours.source[PartId(2)]);
  EXPECT_EQ(colours.source[PartId(1)], kUnmatchedGrey);
  EXPECT_EQ(colours.target[PartId(2)], kUnmatchedGrey);
  Correspondence bad;
  bad.matches.push_back({.source = {PartId(99)}, .target = {PartId(0)}});
  EXPECT_THROW((void)correspondence_colours(bad, chair, table), NotFound);
}

TEST(Palette, RampIsMonotoneInLightness) {
  double previous = -1;
  for (int k = 0; k <= 20; ++k) {
    const Rgb c = ramp_colour(k / 20.0);
    const double lightness = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(lightness, previous) << k;
    previous = lightness;
  }
}

TEST(ShapeDrawing, TrianglesRunBackToFrontAndCarryTheirPartColour) {
  const StructureGraph chair = simple_chair();
  const auto colours = part_colours(chair);
  const ShapeDrawing d = draw_shape(chair, colours, Viewport{0, 0, 400, 400});
  ASSERT_FALSE(d.triangles.empty());
  ASSERT_EQ(d.triangle_part.size(), d.triangles.size());
  EXPECT_TRUE(std::is_sorted(d.triangle_depth.begin(), d.triangle_depth.end()));
  std::set<std::uint32_t> parts_seen;
  for (std::size_t k = 0; k < d.triangles.size(); ++k) {
    const Rgb& base = colours[d.triangle_part[k]];
    const Rgb& fill = d.triangles[k].fill;
    parts_seen.insert(d.triangle_part[k].value);
    // Flat shading scales the base colour by one intensity in [ambient, ambient + diffuse].
    const double f = fill.r / base.r;
    EXPECT_NEAR(fill.g, std::min(1.0, base.g * f), 1e-9);
    EXPECT_NEAR(fill.b, std::min(1.0, base.b * f), 1e-9);
    EXPECT_GE(f, 0.35 - 1e-9);
    EXPECT_LE(f, 1.0 + 1e-9);
  }
  EXPECT_EQ(parts_seen.size(), chair.part_count());
}

TEST(ShapeDrawing, NearPartIsPaintedAfterFarPart) {
  // Two plates facing the viewer of the front view, one behind the other (−y is nearer).
  testing::GraphBuilder b("plates");
  b.add_sheet("far", testing::flat_sheet(Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)));
  b.add_sheet("near", testing::flat_sheet(Vec3(0, -1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)));
  const StructureGraph g = b.build();
  const ShapeDrawing d = draw_shape(g, part_colours(g), Viewport{0, 0, 200, 200}, {.view = View::Front});
  std::size_t last_far = 0;
  std::size_t first_near = d.triangles.size();
  for (std::size_t k = 0; k < d.triangles.size(); ++k) {
    if (d.triangle_part[k] == PartId(0)) last_far = k;
    if (d.triangle_part[k] == PartId(1)) first_near = std::min(first_near, k);
  }
  EXPECT_LT(last_far, first_near);
}

TEST(ShapeDrawing, FillsTheViewportInEveryViewAndLabelsParts) {
  const StructureGraph table = simple_table();
  for (const View v : {View::Iso, View::Front, View::Side, View::Top}) {
    const ShapeDrawing d = draw_shape(table, part_colours(table), Viewport{0, 0, 300, 200}, {.view = v, .has_labels = true});
    const auto box = extent_of(d);
    EXPECT_GE(box.min().x(), 0.0);
    EXPECT_LE(box.max().x(), 300.0);
    EXPECT_GE(box.min().y(), 0.0);
    EXPECT_LE(box.max().y(), 200.0);
    EXPECT_TRUE(box.sizes().x() > 0.8 * 300 || box.sizes().y() > 0.8 * 200) << to_string(v);
    ASSERT_EQ(d.labels.size(), table.part_count());
    EXPECT_EQ(d.labels[0].text, table.parts[PartId(0)].name);
  }
  EXPECT_THROW((void)draw_shape(table, IdVector<PartId, Rgb>(1), Viewport{0, 0, 10, 10}), InvalidInput);
}

TEST(ShapeDrawing, IsDeterministicOnGeneratedShapesOfOtherSeeds) {
  for (const std::uint64_t seed : {7u, 11u, 13u}) {
    const GeneratedShape s = generate_shape(Category::Velocipede, {}, seed);
    const ShapeDrawing a = draw_shape(s.graph, part_colours(s.graph), Viewport{0, 0, 256, 256});
    const ShapeDrawing b = draw_shape(s.graph, part_colours(s.graph), Viewport{0, 0, 256, 256});
    ASSERT_EQ(a.triangles.size(), b.triangles.size());
    EXPECT_EQ(a.triangle_part, b.triangle_part);
    EXPECT_EQ(a.triangle_depth, b.triangle_depth);
    const auto box = extent_of(a);
    EXPECT_GT(box.sizes().maxCoeff(), 0.8 * 256) << seed;
  }
}

TEST(Pictures, CorrespondencePictureListsUnmatchedPartsAndCaption) {
  const StructureGraph chair = simple_chair();
  const StructureGraph table = simple_table();
  Correspondence c;
  c.matches.push_back({.source = {PartId(0)}, .target = {PartId(0)}});
  const DrawList list = correspondence_picture(chair, table, c, {.caption = {"energy 0.1234"}});
  std::vector<std::string> texts;
  for (const auto& item : list.items)
    if (const auto* t = std::get_if<TextLabel>(&item)) texts.push_back(t->text);
  const auto has = [&](const std::string& s) {
    return std::any_of(texts.begin(), texts.end(), [&](const std::string& t) { return t.find(s) != std::string::npos; });
  };
  EXPECT_TRUE(has("source: " + chair.name));
  EXPECT_TRUE(has("target: " + table.name));
  EXPECT_TRUE(has("energy 0.1234"));
  EXPECT_TRUE(has(chair.parts[PartId(1)].name));  // unmatched source part listed
  EXPECT_TRUE(has(table.parts[PartId(1)].name));  // unmatched target part listed
  EXPECT_THROW((void)correspondence_picture(chair, table, c, {.width = 10}), InvalidInput);
}

DistanceMatrix two_blocks() {
  // Shapes 0, 2, 4 close together, 1, 3 close together, the blocks far apart.
  DistanceMatrix d(5);
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = i + 1; j < 5; ++j)
      d.set_symmetric(i, j, (i % 2 == j % 2) ? 0.1 + 0.01 * static_cast<double>(i + j) : 1.0);
  return d;
}

TEST(Pictures, HeatmapOrderGroupsCategoriesOrClusters) {
  const DistanceMatrix d = two_blocks();
  EXPECT_EQ(heatmap_order(d, {"chair", "table", "chair", "table", "chair"}), (std::vector<std::size_t>{0, 2, 4, 1, 3}));
  const auto by_cluster = heatmap_order(d, {});
  ASSERT_EQ(by_cluster.size(), 5u);
  // Each block contiguous in the dendrogram's leaf order.
  std::vector<int> parity;
  for (const auto i : by_cluster) parity.push_back(static_cast<int>(i % 2));
  const auto changes = std::inner_product(parity.begin() + 1, parity.end(), parity.begin(), 0, std::plus<>(),
                                          [](int a, int b) { return a != b ? 1 : 0; });
  EXPECT_EQ(changes, 1);
  EXPECT_THROW((void)heatmap_order(d, {"a"}), InvalidInput);
}

TEST(Pictures, HeatmapColoursCellsByDistanceWithAColourBar) {
  const DistanceMatrix d = two_blocks();
  const std::vector<std::size_t> order{0, 2, 4, 1, 3};
  const DrawList list = heatmap_picture(d, order, {.title = "t", .names = {"a", "b", "c", "d", "e"}});
  // The first 25 items are the cells, row-major in display order.
  ASSERT_GT(list.items.size(), 25u);
  const auto cell = [&](std::size_t r, std::size_t c) { return std::get<FilledPolygon>(list.items[r * 5 + c]).fill; };
  EXPECT_EQ(cell(0, 3), ramp_colour(1.0));  // 0 ↔ 1: the largest distance
  EXPECT_EQ(cell(3, 0), ramp_colour(1.0));
  EXPECT_EQ(cell(0, 1), ramp_colour(0.0));  // 0 ↔ 2: the smallest off-diagonal distance
  std::size_t lines = 0;
  for (const auto& item : list.items) lines += std::holds_alternative<LineSegment>(item) ? 1 : 0;
  EXPECT_EQ(lines, 0u);  // no groups given
  const DrawList grouped = heatmap_picture(d, order, {.groups = {"chair", "table", "chair", "table", "chair"}});
  lines = 0;
  for (const auto& item : grouped.items) lines += std::holds_alternative<LineSegment>(item) ? 1 : 0;
  EXPECT_EQ(lines, 2u);  // one boundary, across both axes
  EXPECT_THROW((void)heatmap_picture(d, {0, 1, 2, 3, 3}), InvalidInput);
}

}  // namespace
}  // namespace topomorph
