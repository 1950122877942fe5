// SPDX-License-Identifier: GPL-3.0-or-later
// The five category generators: deterministic per seed, valid, connected, with coinciding contacts,
// truly symmetric groups, closed meshes, full labels, real topology variation, and an exact variant.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numbers>
#include <set>
#include <string>

#include "core/graph/validate.h"
#include "core/synthetic/collection.h"
#include "core/synthetic/spline_shapes.h"
#include "tests/core/synthetic/mesh_checks.h"

namespace topomorph {
namespace {

constexpr std::size_t kSeeds = 40;

GeneratedShape make(Category c, std::size_t i, bool exact = false, bool turns = true) {
  return generate_shape(c, {.exact = exact, .random_turns = turns}, shape_seed(11, c, i));
}

bool has_label(const GeneratedShape& s, const std::string& prefix) {
  return std::any_of(s.labels.begin(), s.labels.end(), [&](const std::string& l) { return l.rfind(prefix, 0) == 0; });
}
std::size_t count_label(const GeneratedShape& s, const std::string& prefix) {
  return static_cast<std::size_t>(
      std::count_if(s.labels.begin(), s.labels.end(), [&](const std::string& l) { return l.rfind(prefix, 0) == 0; }));
}

// Largest distance from a point of `a` to the nearest point of `b`, both ways.
double hausdorff(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  const auto one_way = [](const std::vector<Vec3>& p, const std::vector<Vec3>& q) {
    double worst = 0.0;
    for (const Vec3& x : p) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec3& y : q) best = std::min(best, (x - y).norm());
      worst = std::max(worst, best);
    }
    return worst;
  };
  return std::max(one_way(a, b), one_way(b, a));
}

// How far the group's generator is from mapping each member onto another member (metres).
double symmetry_error(const StructureGraph& g, const SymmetryGroup& group) {
  const auto& m = group.members;
  const auto& gen = group.generator;
  const auto best_match = [&](const std::vector<Vec3>& mapped_points, PartId self) {
    double best = std::numeric_limits<double>::infinity();
    for (PartId other : m)
      if (other != self) best = std::min(best, hausdorff(mapped_points, g.parts[other].controls()));
    return best;
  };
  double worst = 0.0;
  for (PartId p : m) {
    const auto& c = g.parts[p].controls();
    double e = 0.0;
    switch (group.kind) {
      case SymmetryKind::Reflection:
        e = best_match(mapped(c, reflection(gen.point, gen.normal)), p);
        break;
      case SymmetryKind::Rotation:
        e = best_match(mapped(c, rotation(gen.point, gen.axis, 2 * std::numbers::pi / gen.order)), p);
        break;
      case SymmetryKind::Translation: {
        Affine3 forward = Affine3::Identity(), back = Affine3::Identity();
        forward.translation() = gen.translation;
        back.translation() = -gen.translation;
        e = std::min(best_match(mapped(c, forward), p), best_match(mapped(c, back), p));
        break;
      }
      case SymmetryKind::Unknown:
        return std::numeric_limits<double>::infinity();
    }
    worst = std::max(worst, e);
  }
  return worst;
}

class EveryCategory : public ::testing::TestWithParam<Category> {};

TEST_P(EveryCategory, SameSeedSameShapeOtherSeedOtherShape) {
  const Category c = GetParam();
  const GeneratedShape a = make(c, 3), b = make(c, 3), other = make(c, 4);
  EXPECT_EQ(a.graph, b.graph);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_FALSE(a.graph == other.graph);
}

TEST_P(EveryCategory, ShapeIDoesNotDependOnCountOrOtherCategories) {
  const Category c = GetParam();
  const auto few = generate_collection({.categories = {c}, .count = 3, .seed = 5, .shape = {}});
  const auto many =
      generate_collection({.categories = {kAllCategories.begin(), kAllCategories.end()}, .count = 6, .seed = 5, .shape = {}});
  for (std::size_t i = 0; i < few.size(); ++i) {
    const auto it = std::find_if(many.begin(), many.end(), [&](const CollectionShape& s) { return s.name == few[i].name; });
    ASSERT_NE(it, many.end()) << few[i].name;
    EXPECT_EQ(it->shape.graph, few[i].shape.graph) << few[i].name;
    EXPECT_EQ(it->shape.labels, few[i].shape.labels);
  }
  EXPECT_EQ(few[2].name, std::string(to_string(c)) + "_002");
}

TEST_P(EveryCategory, ValidConnectedLabelledAndMeshed) {
  const Category c = GetParam();
  for (bool exact : {false, true})
    for (std::size_t i = 0; i < kSeeds; ++i) {
      const GeneratedShape s = make(c, i, exact);
      const StructureGraph& g = s.graph;
      SCOPED_TRACE(std::string(to_string(c)) + " " + std::to_string(i) + (exact ? " exact" : " noisy"));
      EXPECT_TRUE(validate(g).empty());
      EXPECT_EQ(g.connected_components().size(), 1u);
      ASSERT_EQ(s.labels.size(), g.part_count());
      for (PartId p : g.parts.ids()) {
        char expected[16];
        std::snprintf(expected, sizeof expected, "p%02zu", p.index());
        EXPECT_EQ(g.parts[p].name, expected);
        const std::string& label = s.labels[p];
        EXPECT_FALSE(label.empty());
        EXPECT_EQ(label.find(".."), std::string::npos);
        EXPECT_TRUE(label.front() != '.' && label.back() != '.') << label;
        EXPECT_TRUE(std::all_of(label.begin(), label.end(), [](char ch) { return (ch >= 'a' && ch <= 'z') || ch == '.'; }))
            << label;
        ASSERT_TRUE(g.parts[p].mesh.has_value());
        EXPECT_TRUE(testing::is_closed_and_oriented(*g.parts[p].mesh)) << label;
        EXPECT_GT(g.parts[p].mesh->signed_volume(), 0.0) << label;
      }
      // Furniture stands on the floor; every shape sits around the origin.
      const Box3 box = g.bounding_box();
      EXPECT_GT(box.max().z(), 0.3);
      if (c != Category::Airplane) {
        EXPECT_NEAR(box.min().z(), 0.0, 0.05);
      }
    }
}

TEST_P(EveryCategory, ContactPointsCoincide) {
  const Category c = GetParam();
  for (bool exact : {false, true})
    for (std::size_t i = 0; i < kSeeds; ++i) {
      const StructureGraph g = make(c, i, exact).graph;
      for (const Contact& k : g.contacts) {
        const Part &a = g.parts[k.a], &b = g.parts[k.b];
        EXPECT_LT((a.point(k.middle_a().u, k.middle_a().v) - b.point(k.middle_b().u, k.middle_b().v)).norm(), 1e-4) << k.name;
        for (std::size_t j = 0; j < k.coords_a.size(); ++j)  // the rest of a seam: within the noise
          EXPECT_LT((a.point(k.coords_a[j].u, k.coords_a[j].v) - b.point(k.coords_b[j].u, k.coords_b[j].v)).norm(), 5e-3)
              << k.name;
      }
    }
}

TEST_P(EveryCategory, GroupsAreSymmetricUnderTheirDetectedGenerator) {
  const Category c = GetParam();
  double worst = 0.0;
  for (bool exact : {false, true})
    for (std::size_t i = 0; i < kSeeds; ++i) {
      const GeneratedShape s = make(c, i, exact);
      const StructureGraph& g = s.graph;
      for (const SymmetryGroup& group : g.groups) {
        ASSERT_NE(group.kind, SymmetryKind::Unknown);
        const double e = symmetry_error(g, group);
        worst = std::max(worst, e);
        // Exact shapes are symmetric to 0.1 mm (spokes end on a spline rim that interpolates its circle
        // to ~10 µm). With 1 mm noise the generator itself is estimated
        // from noisy members, so its error grows with their size (a 1 mm wobble tilts the plane of
        // two fork blades meeting at the head tube by ~0.5°): a few mm plus 2% of the member's size.
        const double size = g.parts[group.members.front()].bounding_box().diagonal().norm();
        EXPECT_LT(e, exact ? 1e-4 : 5e-3 + 0.02 * size) << to_string(c) << " " << i << " group of " << group.members.size() << " "
                                                        << s.labels[group.members.front()] << " " << to_string(group.kind);
      }
    }
  RecordProperty("worst_symmetry_error_m", std::to_string(worst));
}

TEST_P(EveryCategory, ExactIsPlanarAndStraightNoisyIsNot) {
  const Category c = GetParam();
  std::size_t zero_extent = 0, bent_noisy = 0, sheets = 0;
  for (std::size_t i = 0; i < 12; ++i) {
    const GeneratedShape exact = make(c, i, true), noisy = make(c, i, false);
    ASSERT_EQ(exact.graph.part_count(), noisy.graph.part_count());
    EXPECT_EQ(exact.labels, noisy.labels);
    for (PartId p : exact.graph.parts.ids()) {
      const Part& part = exact.graph.parts[p];
      const auto& pts = part.controls();
      // Deviation from the plane (sheets) or line (straight curves) through three spread controls.
      const Vec3 o = pts.front();
      if (!part.is_curve()) {
        ++sheets;
        const BSplineSheet& s = part.sheet();
        const Vec3 n = (s.control(s.count_u() - 1, 0) - o).cross(s.control(0, s.count_v() - 1) - o).normalized();
        for (const Vec3& q : pts) EXPECT_LT(std::abs((q - o).dot(n)), 1e-9) << exact.labels[p];
        const auto& npts = noisy.graph.parts[p].controls();
        const Vec3 no = npts.front();
        double off = 0.0;
        for (const Vec3& q : npts) off = std::max(off, std::abs((q - no).dot(n)));
        if (off > 1e-5) ++bent_noisy;
      }
      const bool straight_kind = exact.labels[p].rfind("leg.front", 0) == 0 || exact.labels[p].rfind("leg.back", 0) == 0 ||
                                 exact.labels[p].find("spoke") != std::string::npos ||
                                 exact.labels[p].find(".bar") != std::string::npos;
      if (part.is_curve() && straight_kind && exact.labels[p] != "handlebar.bar") {
        const Vec3 d = (pts.back() - o).normalized();
        for (const Vec3& q : pts) EXPECT_LT(((q - o) - (q - o).dot(d) * d).norm(), 1e-9) << exact.labels[p];
      }
      const Vec3 extent = part.bounding_box().sizes();
      if (extent.minCoeff() == 0.0) ++zero_extent;
    }
  }
  EXPECT_GT(zero_extent, 0u) << "exact shapes should have parts with a degenerate bounding box";
  if (sheets > 0) {
    EXPECT_GT(bent_noisy, 0u);
  }
}

TEST_P(EveryCategory, RandomTurnsAreSeededAndOptional) {
  const Category c = GetParam();
  std::size_t turned = 0;
  for (std::size_t i = 0; i < 30; ++i) {
    const GeneratedShape with = make(c, i, true, true), without = make(c, i, true, false);
    EXPECT_FALSE(without.turned);
    if (with.turned) {
      ++turned;
      // The turned shape is the unturned one rotated by 180° about z.
      const Vec3 a = with.graph.parts[PartId(0)].controls().front(), b = without.graph.parts[PartId(0)].controls().front();
      EXPECT_NEAR(a.x(), -b.x(), 1e-12);
      EXPECT_NEAR(a.y(), -b.y(), 1e-12);
      EXPECT_NEAR(a.z(), b.z(), 1e-12);
    } else {
      EXPECT_EQ(with.graph, without.graph);
    }
  }
  EXPECT_GT(turned, 5u);
  EXPECT_LT(turned, 25u);
}

INSTANTIATE_TEST_SUITE_P(Synthetic, EveryCategory, ::testing::ValuesIn(kAllCategories),
                         [](const ::testing::TestParamInfo<Category>& info) { return std::string(to_string(info.param)); });

// ---- topology variation over 30 seeds -------------------------------------------------------------

TEST(SyntheticVariation, Chairs) {
  std::set<std::string> legs, backs, arms;
  for (std::size_t i = 0; i < 30; ++i) {
    const GeneratedShape s = make(Category::Chair, i);
    legs.insert(has_label(s, "leg.front")    ? "four"
                : has_label(s, "leg.post")   ? "swivel"
                : has_label(s, "leg.runner") ? "sled"
                                             : "?");
    backs.insert(has_label(s, "back.panel")  ? "panel"
                 : has_label(s, "back.bar")  ? "bars"
                 : has_label(s, "back.slat") ? "slats"
                                             : "?");
    if (!has_label(s, "arm")) {
      arms.insert("none");
    } else {
      // On the seat only: both ends touch the seat; joining: one end touches the back.
      const PartId arm =
          PartId(static_cast<std::size_t>(std::find(s.labels.begin(), s.labels.end(), "arm.left") - s.labels.begin()));
      std::set<std::string> touched;
      for (PartId n : s.graph.neighbours(arm)) touched.insert(s.labels[n]);
      arms.insert(touched == std::set<std::string>{"seat"} ? "seat" : "seat+back");
    }
    const std::size_t bars = count_label(s, "back.bar") + count_label(s, "back.slat");
    if (bars > 0) {
      EXPECT_GE(bars, 2u);
      EXPECT_LE(bars, 6u);
    }
  }
  EXPECT_EQ(legs, (std::set<std::string>{"four", "swivel", "sled"}));
  EXPECT_EQ(backs, (std::set<std::string>{"panel", "bars", "slats"}));
  EXPECT_EQ(arms, (std::set<std::string>{"none", "seat", "seat+back"}));
}

TEST(SyntheticVariation, Tables) {
  std::set<std::string> bases;
  bool aprons = false, shelf = false, round = false, square_rotation = false;
  for (std::size_t i = 0; i < 30; ++i) {
    const GeneratedShape s = make(Category::Table, i);
    const auto fl = std::find(s.labels.begin(), s.labels.end(), "leg.front.left");
    bool crossed = false;
    if (fl != s.labels.end())
      for (PartId n : s.graph.neighbours(PartId(static_cast<std::size_t>(fl - s.labels.begin()))))
        crossed |= s.labels[n] == "leg.back.left";
    bases.insert(has_label(s, "leg.pedestal") ? "pedestal"
                 : has_label(s, "leg.panel")  ? "trestle"
                 : crossed                    ? "crossed"
                                              : "legs");
    aprons |= has_label(s, "apron");
    shelf |= has_label(s, "shelf");
    round |= s.graph.parts[PartId(0)].sheet().count_u() == 5 && s.graph.parts[PartId(0)].sheet().count_v() == 5;
    for (const SymmetryGroup& g : s.graph.groups) square_rotation |= g.kind == SymmetryKind::Rotation && g.members.size() == 4;
  }
  EXPECT_EQ(bases, (std::set<std::string>{"legs", "pedestal", "crossed", "trestle"}));
  EXPECT_TRUE(aprons);
  EXPECT_TRUE(shelf);
  EXPECT_TRUE(round);
  EXPECT_TRUE(square_rotation);
}

TEST(SyntheticVariation, Beds) {
  std::set<std::size_t> legs;
  bool panel = false, posts = false, footboard = false, no_footboard = false, rails = false;
  for (std::size_t i = 0; i < 30; ++i) {
    const GeneratedShape s = make(Category::Bed, i);
    legs.insert(count_label(s, "leg."));
    panel |= has_label(s, "headboard.panel");
    posts |= has_label(s, "headboard.post");
    footboard |= has_label(s, "footboard");
    no_footboard |= !has_label(s, "footboard");
    rails |= has_label(s, "rail.side");
  }
  EXPECT_EQ(legs, (std::set<std::size_t>{4, 6}));
  EXPECT_TRUE(panel && posts && footboard && no_footboard && rails);
}

TEST(SyntheticVariation, Velocipedes) {
  std::set<std::size_t> wheels;
  bool spokes = false, discs = false, diamond = false, step_through = false;
  for (std::size_t i = 0; i < 30; ++i) {
    const GeneratedShape s = make(Category::Velocipede, i);
    std::size_t rims = 0;
    for (const auto& l : s.labels) rims += l.size() > 4 && l.substr(l.size() - 4) == ".rim";
    wheels.insert(rims);
    spokes |= has_label(s, "wheel.front.spoke");
    discs |= has_label(s, "wheel.front.disc");
    diamond |= has_label(s, "frame.tube.top");
    step_through |= has_label(s, "frame.tube.down") && !has_label(s, "frame.tube.top");
    for (const char* part :
         {"fork.left", "fork.right", "handlebar.bar", "handlebar.stem", "seat.saddle", "seat.post", "crank.left", "pedal.right"})
      EXPECT_TRUE(has_label(s, part)) << part;
  }
  EXPECT_EQ(wheels, (std::set<std::size_t>{2, 3})) << "bicycles and tricycles";
  EXPECT_TRUE(spokes && discs && diamond && step_through);
}

TEST(SyntheticVariation, Airplanes) {
  std::set<std::size_t> engines, fins;
  bool swept = false, straight = false, canards = false;
  for (std::size_t i = 0; i < 30; ++i) {
    const GeneratedShape s = make(Category::Airplane, i);
    engines.insert(count_label(s, "engine."));
    fins.insert(count_label(s, "tail."));
    canards |= has_label(s, "wing.canard");
    const auto it = std::find(s.labels.begin(), s.labels.end(), "wing.main.left");
    ASSERT_NE(it, s.labels.end());
    const BSplineSheet& w = s.graph.parts[PartId(static_cast<std::size_t>(it - s.labels.begin()))].sheet();
    const Vec3 le = w.point(1, 0) - w.point(0, 0);
    (std::abs(le.x()) / std::abs(le.y()) > 0.3 ? swept : straight) = true;
  }
  EXPECT_EQ(engines, (std::set<std::size_t>{0, 2, 4}));
  EXPECT_EQ(fins, (std::set<std::size_t>{1, 2, 3}));
  EXPECT_TRUE(swept && straight && canards);
}

TEST(SyntheticCollection, SummaryCountsAndRejectsRepeats) {
  const auto shapes = generate_collection({.categories = {Category::Chair, Category::Bed}, .count = 4, .seed = 9, .shape = {}});
  ASSERT_EQ(shapes.size(), 8u);
  const auto summary = summarize_collection(shapes);
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].category, Category::Chair);
  EXPECT_EQ(summary[0].shapes, 4u);
  EXPECT_LE(summary[0].parts_min, summary[0].parts_median);
  EXPECT_LE(summary[0].parts_median, summary[0].parts_max);
  EXPECT_THROW((void)generate_collection({.categories = {Category::Bed, Category::Bed}, .count = 1, .seed = 1, .shape = {}}),
               InvalidInput);
  EXPECT_THROW((void)generate_shape(Category::Chair, {.exact = false, .noise = -1.0, .random_turns = true}, 1), InvalidInput);
  EXPECT_EQ(parse_category("velocipede"), Category::Velocipede);
  EXPECT_FALSE(parse_category("sofa"));
}

}  // namespace
}  // namespace topomorph
