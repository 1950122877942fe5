// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/geotopo/cover_unmatched.h: parts lying on a source part are covered whatever the
// proportions, parts the source lacks are not; the completion inside correspond().
#include "core/geotopo/cover_unmatched.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/geotopo/correspond.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::flat_sheet;
using testing::GraphBuilder;
using testing::line_curve;

// A bed base (1 m wide) with a panel headboard at its head end (+y).
StructureGraph panel_bed() {
  GraphBuilder b("panel_bed");
  b.add_sheet("base", flat_sheet({-0.5, -1.0, 0.3}, {1.0, 0, 0}, {0, 2.0, 0}));
  b.add_sheet("panel", flat_sheet({-0.5, 1.0, 0.3}, {1.0, 0, 0}, {0, 0, 0.7}));
  b.add_contact("base", "panel", {0.5, 1.0}, {0.5, 0.0});
  return b.build();
}

// A wider bed (1.6 m) whose headboard is two posts, a rail and four bars, plus a low footboard of
// two posts, which the panel bed lacks.
StructureGraph bar_bed() {
  GraphBuilder b("bar_bed");
  b.add_sheet("base", flat_sheet({-0.8, -1.0, 0.3}, {1.6, 0, 0}, {0, 2.0, 0}));
  for (const double x : {-0.8, 0.8}) {
    const std::string post = x < 0 ? "post.right" : "post.left";
    b.add_curve(post, line_curve({x, 1.0, 0.3}, {x, 1.0, 1.0}));
    b.add_contact("base", post, {x < 0 ? 0.0 : 1.0, 1.0}, {0.0, 0.0});
  }
  b.add_curve("rail", line_curve({-0.8, 1.0, 0.95}, {0.8, 1.0, 0.95}));
  b.add_contact("post.right", "rail", {0.93, 0}, {0.0, 0});
  b.add_contact("post.left", "rail", {0.93, 0}, {1.0, 0});
  std::vector<std::string> bars;
  for (int k = 1; k <= 4; ++k) {
    const double x = -0.8 + 1.6 * k / 5.0;
    const std::string bar = "bar" + std::to_string(k);
    b.add_curve(bar, line_curve({x, 1.0, 0.3}, {x, 1.0, 0.95}));
    b.add_contact("base", bar, {k / 5.0, 1.0}, {0.0, 0});
    b.add_contact("rail", bar, {k / 5.0, 0}, {1.0, 0});
    bars.push_back(bar);
  }
  b.add_group(bars);
  for (const double x : {-0.8, 0.8}) {
    const std::string post = x < 0 ? "foot.right" : "foot.left";
    b.add_curve(post, line_curve({x, -1.0, 0.3}, {x, -1.0, 0.6}));
    b.add_contact("base", post, {x < 0 ? 0.0 : 1.0, 0.0}, {0.0, 0});
  }
  return b.build();
}

PartId part_named(const StructureGraph& g, const std::string& name) {
  for (PartId p : g.parts.ids())
    if (g.parts[p].name == name) return p;
  ADD_FAILURE() << "no part " << name;
  return {};
}

TEST(CoverUnmatched, PartsOnTheSourcePanelAreCoveredAndTheFootboardIsNot) {
  const StructureGraph source = panel_bed(), target = bar_bed();
  const ShapeSamples s(source), t(target);
  std::vector<PartId> open;
  for (PartId p : target.parts.ids())
    if (target.parts[p].name != "base") open.push_back(p);
  const auto covered = cover_unmatched_targets(s, t, open, 0.04);
  std::set<std::string> covered_names;
  for (const auto& [a, b] : covered) {
    EXPECT_EQ(source.parts[a].name, "panel") << target.parts[b].name;
    covered_names.insert(target.parts[b].name);
  }
  EXPECT_EQ(covered_names, (std::set<std::string>{"post.right", "post.left", "rail", "bar1", "bar2", "bar3", "bar4"}));
  EXPECT_TRUE(std::is_sorted(covered.begin(), covered.end(), [](const auto& x, const auto& y) { return x.second < y.second; }));
}

TEST(CoverUnmatched, OffOrNothingOpenCoversNothing) {
  const StructureGraph source = panel_bed(), target = bar_bed();
  const ShapeSamples s(source), t(target);
  const std::vector<PartId> open{part_named(target, "bar1")};
  EXPECT_TRUE(cover_unmatched_targets(s, t, open, 0.0).empty());
  EXPECT_TRUE(cover_unmatched_targets(s, t, {}, 0.04).empty());
  EXPECT_EQ(cover_unmatched_targets(s, t, open, 0.04).size(), 1u);
}

TEST(CoverUnmatched, CorrespondMatchesThePanelToTheWholeHeadboard) {
  const StructureGraph source = panel_bed(), target = bar_bed();
  GeoTopoOptions options{};
  options.both_directions = false;  // the panel bed is the searched source
  const GeoTopoResult covered = correspond(source, target, options);
  const PartId panel = part_named(source, "panel");
  std::set<std::string> panel_targets;
  for (const auto& [a, b] : covered.correspondence.pairs())
    if (a == panel) panel_targets.insert(target.parts[b].name);
  EXPECT_EQ(panel_targets, (std::set<std::string>{"post.right", "post.left", "rail", "bar1", "bar2", "bar3", "bar4"}));
  const std::vector<PartId> expected_open{part_named(target, "foot.right"), part_named(target, "foot.left")};
  std::vector<PartId> open = covered.unmatched_target;
  std::sort(open.begin(), open.end());
  std::vector<PartId> expected = expected_open;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(open, expected);
  EXPECT_DOUBLE_EQ(
      covered.energy,
      correspond(source, target, GeoTopoOptions{.both_directions = false, .reporting = {.cover_distance = 0.0}}).energy)
      << "coverage completion adds matches, never changes the energy";

  options.reporting.cover_distance = 0.0;  // the thesis' output: the one-to-one group search reaches one group
  const GeoTopoResult plain = correspond(source, target, options);
  EXPECT_GT(plain.unmatched_target.size(), 2u);
}

}  // namespace
}  // namespace topomorph
