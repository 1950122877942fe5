// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/geotopo/expand_groups.h (issue 15 class 1): matched arrays pair member ↔ member by
// position where positions tell them apart, all × all only where they do not.
#include "core/geotopo/expand_groups.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "core/geotopo/correspond.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::flat_sheet;
using testing::GraphBuilder;
using testing::line_curve;

using NamePairs = std::set<std::pair<std::string, std::string>>;

// Pairs whose source name starts with `a` and target name with `b`.
NamePairs pairs_between(const GeoTopoResult& r, const StructureGraph& s, const StructureGraph& t, const std::string& a,
                        const std::string& b) {
  NamePairs out;
  for (const auto& [x, y] : r.correspondence.pairs())
    if (s.parts[x].name.starts_with(a) && t.parts[y].name.starts_with(b)) out.emplace(s.parts[x].name, t.parts[y].name);
  return out;
}

// Four legs at the corners of a square of side `w` under a top at height `h`; with `aprons`, four
// horizontal rails just under the top, one per side, each the previous turned a quarter about the
// vertical axis (a rotational group of curves running around the axis); with `stretchers` the same
// low between the legs.
StructureGraph four_leg_frame(const std::string& name, double w, double h, bool aprons, bool stretchers, bool top_sheet) {
  GraphBuilder b(name);
  const double r = w / 2;
  if (top_sheet) b.add_sheet("top", flat_sheet({-r - 0.03, -r - 0.03, h}, {w + 0.06, 0, 0}, {0, w + 0.06, 0}));
  const Vec3 corner[4] = {{-r, -r, 0}, {r, -r, 0}, {r, r, 0}, {-r, r, 0}};  // counter-clockwise: front left first
  const char* legs[4] = {"leg.front.left", "leg.front.right", "leg.back.right", "leg.back.left"};
  for (int k = 0; k < 4; ++k) {
    b.add_curve(legs[k], line_curve(corner[k], corner[k] + Vec3(0, 0, h)));
    if (top_sheet)
      b.add_contact("top", legs[k], {(corner[k].x() + r + 0.03) / (w + 0.06), (corner[k].y() + r + 0.03) / (w + 0.06)}, {1.0, 0});
  }
  b.add_group({legs[0], legs[1], legs[2], legs[3]});
  const char* sides[4] = {"front", "right", "back", "left"};
  auto rails = [&](const std::string& kind, double z) {
    std::vector<std::string> names;
    for (int k = 0; k < 4; ++k) {
      const std::string n = kind + "." + sides[k];
      const Vec3 a = corner[k] + Vec3(0, 0, z), c = corner[(k + 1) % 4] + Vec3(0, 0, z);
      b.add_curve(n, line_curve(a, c));
      b.add_contact(n, legs[k], {0.0, 0}, {z / h, 0});
      b.add_contact(n, legs[(k + 1) % 4], {1.0, 0}, {z / h, 0});
      names.push_back(n);
    }
    b.add_group(names);
  };
  if (aprons) rails("apron", h - 0.06);
  if (stretchers) rails("stretcher", 0.15);
  if (!top_sheet) {
    b.add_sheet("seat", flat_sheet({-r - 0.02, -r - 0.02, h}, {w + 0.04, 0, 0}, {0, w + 0.04, 0}));
    for (int k = 0; k < 4; ++k)
      b.add_contact("seat", legs[k], {(corner[k].x() + r + 0.02) / (w + 0.04), (corner[k].y() + r + 0.02) / (w + 0.04)},
                    {1.0, 0});
  }
  return b.build();
}

// A seat on a post over `feet` curves fanning out from its foot, away from the axis.
StructureGraph swivel_chair(int feet, double reach, double phase) {
  GraphBuilder b("swivel_" + std::to_string(feet));
  b.add_sheet("seat", flat_sheet({-0.22, -0.22, 0.45}, {0.44, 0, 0}, {0, 0.44, 0}));
  b.add_curve("post", line_curve({0, 0, 0.08}, {0, 0, 0.45}));
  b.add_contact("seat", "post", {0.5, 0.5}, {1.0, 0});
  std::vector<std::string> names;
  for (int k = 0; k < feet; ++k) {
    const double a = 2 * std::numbers::pi * k / feet + phase;
    const std::string name = "foot" + std::to_string(k);
    b.add_curve(name, line_curve({0, 0, 0.08}, {reach * std::cos(a), reach * std::sin(a), 0.0}));
    b.add_contact("post", name, {0.0, 0}, {0.0, 0});
    names.push_back(name);
  }
  b.add_group(names);
  return b.build();
}

// A bench: a seat board on four legs, and a back of `slats` upright slats (a translational array)
// between the seat and a top rail.
StructureGraph slatted_bench(int slats, double width) {
  GraphBuilder b("bench_" + std::to_string(slats));
  const double r = width / 2;
  b.add_sheet("seat", flat_sheet({-r, -0.2, 0.45}, {width, 0, 0}, {0, 0.4, 0}));
  b.add_curve("rail", line_curve({-r, 0.18, 0.9}, {r, 0.18, 0.9}));
  const Vec3 corner[4] = {{-r + 0.04, -0.16, 0}, {r - 0.04, -0.16, 0}, {r - 0.04, 0.16, 0}, {-r + 0.04, 0.16, 0}};
  std::vector<std::string> legs, names;
  for (int k = 0; k < 4; ++k) {
    const std::string n = "leg" + std::to_string(k);
    b.add_curve(n, line_curve(corner[k], corner[k] + Vec3(0, 0, 0.45)));
    b.add_contact("seat", n, {(corner[k].x() + r) / width, (corner[k].y() + 0.2) / 0.4}, {1.0, 0});
    legs.push_back(n);
  }
  b.add_group(legs);
  for (int k = 0; k < slats; ++k) {
    const double x = -r + 0.1 + (width - 0.2) * k / (slats - 1);
    const std::string n = "slat" + std::to_string(k);
    b.add_curve(n, line_curve({x, 0.18, 0.45}, {x, 0.18, 0.9}));
    b.add_contact("seat", n, {(x + r) / width, 0.95}, {0.0, 0});
    b.add_contact("rail", n, {(x + r) / width, 0}, {1.0, 0});
    names.push_back(n);
  }
  b.add_group(names);
  return b.build();
}

TEST(GroupExpansion, FourApronsPairSideToSideNotAllByAll) {
  const StructureGraph a = four_leg_frame("table_a", 1.0, 0.75, true, false, true);
  const StructureGraph b = four_leg_frame("table_b", 0.8, 0.72, true, false, true);
  for (const auto& [s, t] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
    const GeoTopoResult r = correspond(*s, *t);
    const NamePairs aprons = pairs_between(r, *s, *t, "apron", "apron");
    EXPECT_EQ(aprons.size(), 4u) << "each apron pairs with one apron, not all four";
    std::set<std::string> sources, targets;
    for (const auto& [x, y] : aprons) {
      sources.insert(x);
      targets.insert(y);
    }
    EXPECT_EQ(sources.size(), 4u);
    EXPECT_EQ(targets.size(), 4u);
  }
}

TEST(GroupExpansion, StretchersOfAFourLegChairDoNotPairAllByAllWithTheFeetOfASwivelChair) {
  const StructureGraph legs = four_leg_frame("stretcher_chair", 0.4, 0.45, false, true, false);
  const StructureGraph swivel = swivel_chair(5, 0.3, 0.2);
  const GeoTopoResult forward = correspond(legs, swivel), backward = correspond(swivel, legs);
  // At most one foot per stretcher and one stretcher per foot (the search's own pairing: 4 stretchers
  // onto 5 feet), never 4 × 5.
  const std::size_t f = pairs_between(forward, legs, swivel, "stretcher", "foot").size();
  const std::size_t b = pairs_between(backward, swivel, legs, "foot", "stretcher").size();
  EXPECT_GE(f + b, 1u) << "the stretchers are matched onto the feet (else this test shows nothing)";
  EXPECT_LE(f, 5u);
  EXPECT_LE(b, 5u);
}

TEST(GroupExpansion, ArraysOfOtherCountsPairAllByAllACopyPairsOneToOne) {
  const StructureGraph five = slatted_bench(5, 1.2), three = slatted_bench(3, 1.0);
  EXPECT_EQ(pairs_between(correspond(five, three), five, three, "slat", "slat").size(), 15u)
      << "five slats against three: positions do not tell them apart";
  const NamePairs self = pairs_between(correspond(five, five), five, five, "slat", "slat");
  EXPECT_EQ(self,
            (NamePairs{{"slat0", "slat0"}, {"slat1", "slat1"}, {"slat2", "slat2"}, {"slat3", "slat3"}, {"slat4", "slat4"}}));
  // With the tolerance off, every slat of the copy pairs with every slat (the previous behaviour).
  GeoTopoOptions all_by_all;
  all_by_all.reporting.position_pairing_tolerance = 0.0;
  EXPECT_EQ(pairs_between(correspond(five, five, all_by_all), five, five, "slat", "slat").size(), 25u);
}

TEST(GroupExpansion, PairsMembersByPositionOnlyWhenEachLiesOnOneCounterpart) {
  StructureGraph noisy = slatted_bench(5, 1.2);
  for (Part& part : noisy.parts)
    for (std::size_t k = 0; k < part.controls().size(); ++k) part.controls()[k] += 0.001 * Vec3(k % 2 ? 1 : -1, 0.5, 0);
  const ShapeSamples five(slatted_bench(5, 1.2)), copy(noisy), wider(slatted_bench(5, 1.4)), three(slatted_bench(3, 1.2));
  auto slats = [](const ShapeSamples& s) -> const SearchGroup& { return s.groups()[s.group_of(s.graph().part_id("slat0"))]; };
  ASSERT_EQ(slats(five).members.size(), 5u);
  const double tolerance = GeoTopoOptions{}.reporting.position_pairing_tolerance;
  const auto same = pair_members_by_position(slats(five), five, slats(copy), copy, tolerance);
  ASSERT_TRUE(same.has_value());
  for (std::size_t i = 0; i < same->size(); ++i)
    EXPECT_EQ(copy.graph().parts[slats(copy).members[(*same)[i]]].name, five.graph().parts[slats(five).members[i]].name);
  EXPECT_FALSE(pair_members_by_position(slats(five), five, slats(three), three, tolerance).has_value()) << "other counts";
  EXPECT_FALSE(pair_members_by_position(slats(five), five, slats(wider), wider, tolerance).has_value()) << "a wider bench";
  EXPECT_FALSE(pair_members_by_position(slats(five), five, slats(copy), copy, 0.0).has_value()) << "off";
  // Slats shifted by half their spacing lie between two counterparts: not told apart, even with
  // a wide tolerance.
  StructureGraph shifted = slatted_bench(5, 1.2);
  for (int k = 0; k < 5; ++k)
    for (Vec3& c : shifted.parts[shifted.part_id("slat" + std::to_string(k))].controls()) c.x() += 0.125;
  const ShapeSamples half(shifted);
  EXPECT_FALSE(pair_members_by_position(slats(five), five, slats(half), half, 0.4).has_value());
}

TEST(GroupExpansion, OnlyArraysOfInterchangeableMembersAreRepeated) {
  const ShapeSamples swivel(swivel_chair(4, 0.3, 0.1)), chair(four_leg_frame("c", 0.4, 0.45, false, true, false)),
      bench(slatted_bench(4, 1.0));
  auto group_of = [](const ShapeSamples& s, const std::string& part) -> const SearchGroup& {
    return s.groups()[s.group_of(s.graph().part_id(part))];
  };
  EXPECT_TRUE(is_repeated_group(group_of(swivel, "foot0"), swivel)) << "four feet fanning out";
  EXPECT_TRUE(is_repeated_group(group_of(bench, "slat0"), bench)) << "a translational array";
  ASSERT_EQ(group_of(chair, "stretcher.front").kind, SymmetryKind::Rotation);
  ASSERT_EQ(group_of(chair, "stretcher.front").members.size(), 4u);
  EXPECT_FALSE(is_repeated_group(group_of(chair, "stretcher.front"), chair)) << "four stretchers run around the axis";
  EXPECT_FALSE(is_repeated_group(group_of(chair, "leg.front.left"), chair)) << "four legs run along the axis";
}

}  // namespace
}  // namespace topomorph
