// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 15 class 5: a shape against itself, a 180°-turned copy and a copy with 1 mm noise gives each
// part ↔ itself (the authors' SimpleChair1 and generated shapes of every category).
#include <gtest/gtest.h>

#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/geotopo/correspond.h"
#include "core/synthetic/collection.h"
#include "storage/shape_io.h"
#include "tests/support/shared_data.h"

namespace topomorph {
namespace {

std::vector<std::pair<PartId, PartId>> identity_pairs(const StructureGraph& g) {
  std::vector<std::pair<PartId, PartId>> out;
  for (PartId p : g.parts.ids()) out.emplace_back(p, p);
  return out;
}

// Turned 180° about the vertical axis through a point off the shape (shifted as well).
StructureGraph turned_copy(StructureGraph g) {
  Affine3 a = Affine3::Identity();
  a.translate(Vec3(0.7, -0.4, 0.0));
  a.rotate(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitZ()));
  g.transform(a);
  return g;
}

// Every control point moved by Gaussian noise of `rms` (per axis) — 1 mm on a shape about 1 m high.
StructureGraph noisy_copy(StructureGraph g, double rms, std::uint64_t seed) {
  Rng rng(seed);
  for (Part& part : g.parts)
    for (Vec3& c : part.controls()) c += rms * Vec3(rng.normal(), rng.normal(), rng.normal());
  return g;
}

std::string listing(const GeoTopoResult& r, const StructureGraph& g) {
  std::string text;
  for (const auto& [s, t] : r.correspondence.pairs()) text += g.parts[s].name + "->" + g.parts[t].name + " ";
  return text;
}

// The answer for a copy: the identity. A shape that is itself symmetric under the half turn (most
// generated tables) is the same shape turned, so there the part it lands on is as good an answer as
// the part it came from (and 1 mm of noise may tip the energy either way): then a one-to-one answer
// is demanded instead.
void expect_self(const StructureGraph& g, const StructureGraph& copy, bool half_turn_symmetric, const std::string& what) {
  const GeoTopoResult r = correspond(g, copy);
  if (!half_turn_symmetric) {
    EXPECT_TRUE(r.correspondence.pairs() == identity_pairs(g)) << what << ": " << listing(r, g);
    return;
  }
  std::set<PartId> s_seen, t_seen;
  for (const auto& [s, t] : r.correspondence.pairs()) {
    s_seen.insert(s);
    t_seen.insert(t);
  }
  EXPECT_EQ(r.correspondence.pairs().size(), g.part_count()) << what << ": " << listing(r, g);
  EXPECT_EQ(s_seen.size(), g.part_count()) << what;
  EXPECT_EQ(t_seen.size(), g.part_count()) << what;
}

// Whether the shape turned half about its own vertical centre line is the same shape (within the
// noise): the turned search of the shape against itself then costs no more than the upright one.
bool is_half_turn_symmetric(const StructureGraph& g) {
  GeoTopoOptions o;
  o.alignment.turn_by_alignment = false;
  o.both_directions = false;
  const GeoTopoResult r = correspond(g, g, o);
  double up = 1.0, down = 1.0;
  for (const SearchRun& run : r.trace.runs) (run.turned ? down : up) = run.energy;
  return down < up + 2e-3;
}

TEST(SelfCorrespondence, AuthorsSimpleChairAgainstItselfATurnedAndANoisyCopyIsTheIdentity) {
  TOPOMORPH_REQUIRE_CHAIR_PAIR(dir);
  const StructureGraph chair = storage::read_shape(dir / "Source" / "SimpleChair1.xml");
  const double height = chair.bounding_box().sizes().z();
  expect_self(chair, chair, false, "itself");
  expect_self(chair, turned_copy(chair), false, "turned");
  expect_self(chair, noisy_copy(chair, 0.001 * height, 15), false, "noisy");
}

TEST(SelfCorrespondence, GeneratedShapesOfEveryCategoryAgainstTheirCopiesAreTheIdentity) {
  for (Category c : {Category::Chair, Category::Table, Category::Bed, Category::Velocipede, Category::Airplane})
    for (std::uint64_t seed : {3u, 8u}) {
      const GeneratedShape shape = generate_shape(c, ShapeOptions{.random_turns = false}, seed);
      const StructureGraph& g = shape.graph;
      const std::string name = std::string(to_string(c)) + " seed " + std::to_string(seed);
      const double height = g.bounding_box().sizes().z();
      const bool symmetric = is_half_turn_symmetric(g);
      expect_self(g, g, false, name + " itself");
      expect_self(g, turned_copy(g), symmetric, name + " turned");
      expect_self(g, noisy_copy(g, 0.001 * height, seed), symmetric, name + " noisy");
    }
}

}  // namespace
}  // namespace topomorph
