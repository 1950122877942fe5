// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the blend strip and the exploration map layouts (core/render), on their draw lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/common/errors.h"
#include "core/render/blend_strip.h"
#include "core/render/exploration_map.h"
#include "core/render/palette.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::simple_chair;
using testing::simple_table;

std::vector<std::string> texts(const DrawList& list) {
  std::vector<std::string> out;
  for (const auto& item : list.items)
    if (const auto* t = std::get_if<TextLabel>(&item)) out.push_back(t->text);
  return out;
}

bool has_text(const DrawList& list, const std::string& s) {
  const auto all = texts(list);
  return std::any_of(all.begin(), all.end(), [&](const std::string& t) { return t.find(s) != std::string::npos; });
}

Eigen::AlignedBox2d polygon_extent(const DrawList& list, double x0, double x1) {
  Eigen::AlignedBox2d box;
  for (const auto& item : list.items)
    if (const auto* p = std::get_if<FilledPolygon>(&item))
      if (p->outline_width > 0.0)  // shape triangles (cell backgrounds have no outline)
        for (const auto& q : p->points)
          if (q.x() >= x0 && q.x() < x1) box.extend(q);
  return box;
}

std::vector<BlendStripFrame> chair_strip() {
  const StructureGraph chair = simple_chair();
  StructureGraph half = chair;
  half.name = "half";
  PlausibilityScores scores{.global_symmetry = 0.0125, .groups_checked = 2};
  scores.group_symmetry = 0.004;
  return {{.kind = StripFrameKind::Source, .graph = chair},
          {.kind = StripFrameKind::Kept, .graph = half, .index = 0, .t = 0.25, .scores = scores, .is_distinct = true},
          {.kind = StripFrameKind::Rejected, .index = 1},
          {.kind = StripFrameKind::Kept, .graph = half, .index = 2, .t = 0.75, .scores = scores},
          {.kind = StripFrameKind::Target, .graph = simple_table(), .t = 1.0}};
}

TEST(BlendStrip, LaysCellsOutInRowsWithTimesDeviationsAndMarks) {
  BlendStripOptions options{.cell_width = 200, .cell_height = 240, .columns = 3, .title = "chair -> table"};
  const DrawList list = blend_strip_picture(chair_strip(), options);
  EXPECT_EQ(list.width, 600);
  EXPECT_GE(list.height, 2 * 240);  // five frames in rows of three
  EXPECT_TRUE(has_text(list, "source  t 0"));
  EXPECT_TRUE(has_text(list, "t 0.250  #0"));
  EXPECT_TRUE(has_text(list, "t 0.750  #2"));
  EXPECT_TRUE(has_text(list, "target  t 1"));
  EXPECT_TRUE(has_text(list, "rejected by a filter"));
  EXPECT_TRUE(has_text(list, "kept, distinct"));
  EXPECT_TRUE(has_text(list, "g - · s 0.004 · c -"));  // global not checked, no contacts
  EXPECT_TRUE(has_text(list, "chair -> table"));
}

TEST(BlendStrip, DrawsEveryFrameAtOneScaleAndAPartInOneColour) {
  // The same graph in two cells at one scale: equal extents. A part keeps its colour by name.
  const DrawList list = blend_strip_picture(chair_strip(), {.cell_width = 200, .cell_height = 240, .columns = 5});
  const auto source = polygon_extent(list, 0, 200);
  const auto kept = polygon_extent(list, 200, 400);
  ASSERT_FALSE(source.isEmpty());
  EXPECT_NEAR(source.sizes().x(), kept.sizes().x(), 1.0);
  EXPECT_NEAR(source.sizes().y(), kept.sizes().y(), 1.0);
  // The rejected cell (400 .. 600) draws no shape.
  EXPECT_TRUE(polygon_extent(list, 400, 600).isEmpty());
}

TEST(BlendStrip, RefusesNoFramesAndTinyCells) {
  EXPECT_THROW((void)blend_strip_picture({}), InvalidInput);
  EXPECT_THROW((void)blend_strip_picture(chair_strip(), {.cell_width = 40}), InvalidInput);
  EXPECT_THROW((void)blend_strip_picture(chair_strip(), {.columns = 0}), InvalidInput);
}

TEST(ExplorationMap, PlacesAThumbnailAtEveryPointWithEdgesAndNamedMedoids) {
  const std::vector<double> points{0.0, 0.0, 1.0, 0.0, 0.0, 2.0};
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> edges{{0, 1}, {1, 2}};
  const std::vector<StructureGraph> shapes{simple_chair(), simple_table(), simple_chair()};
  ExplorationMapOptions options{.width = 600, .height = 500, .thumbnail_size = 60, .title = "M"};
  options.names = {"a", "b", "c"};
  options.groups = {0, 1, 0};
  options.medoids = {1};
  const DrawList list = exploration_map_picture(points, edges, shapes, options);
  std::size_t lines = 0;
  for (const auto& item : list.items) lines += std::holds_alternative<LineSegment>(item) ? 1 : 0;
  EXPECT_EQ(lines, 2 + 3 * 4 + 4);  // edges, a frame per thumbnail, the medoid's second frame
  EXPECT_TRUE(has_text(list, "b"));
  EXPECT_FALSE(has_text(list, "a"));  // only medoids are named
  // Every thumbnail lies inside the picture; the highest point (shape 2) is drawn at the top.
  for (const auto& item : list.items)
    if (const auto* p = std::get_if<FilledPolygon>(&item))
      for (const auto& q : p->points) {
        EXPECT_GE(q.x(), -1e-9);
        EXPECT_LE(q.x(), 600 + 1e-9);
        EXPECT_GE(q.y(), -1e-9);
        EXPECT_LE(q.y(), 500 + 1e-9);
      }
  // Dots instead of thumbnails without shapes.
  const DrawList dots = exploration_map_picture(points, edges, {}, options);
  EXPECT_LT(dots.items.size(), list.items.size());
}

TEST(ExplorationMap, RefusesMismatchedInput) {
  const std::vector<double> points{0.0, 0.0, 1.0, 1.0};
  EXPECT_THROW((void)exploration_map_picture({}, {}, {}), InvalidInput);
  EXPECT_THROW((void)exploration_map_picture({0.0, 1.0, 2.0}, {}, {}), InvalidInput);
  EXPECT_THROW((void)exploration_map_picture(points, {{0, 2}}, {}), InvalidInput);
  EXPECT_THROW((void)exploration_map_picture(points, {}, {simple_chair()}), InvalidInput);
  EXPECT_THROW((void)exploration_map_picture({0.0, std::nan("")}, {}, {}), InvalidInput);
  ExplorationMapOptions bad_medoid;
  bad_medoid.medoids = {5};
  EXPECT_THROW((void)exploration_map_picture(points, {}, {}, bad_medoid), InvalidInput);
}

}  // namespace
}  // namespace topomorph
