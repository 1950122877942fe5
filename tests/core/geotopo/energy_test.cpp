// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of core/geotopo/energy.h: the incremental energy against the full-recompute oracle.
#include "core/geotopo/energy.h"

#include <gtest/gtest.h>

#include "core/common/rng.h"
#include "core/geotopo/beam_search.h"
#include "tests/support/graph_builders.h"

namespace topomorph {
namespace {

using testing::simple_chair;
using testing::simple_table;

EnergyContext context_of(const ShapeSamples& s, const ShapeSamples& t, EnergyForm form = EnergyForm::Code) {
  EnergyContext c;
  c.source = &s;
  c.target = &t;
  c.form = form;
  return c;
}

TEST(Energy, UndeformedShapeHasZeroEnergy) {
  const ShapeSamples s(simple_chair());
  DeformedShape state(s);
  EnergyScratch scratch;
  const auto ctx = context_of(s, s);
  const CorrespondenceEnergy e = evaluate_energy(ctx, state, scratch);
  EXPECT_NEAR(e.total, 0.0, 1e-12);
  const CorrespondenceEnergy full = evaluate_energy_full(ctx, state);
  EXPECT_NEAR(full.total, 0.0, 1e-12);
  EXPECT_NEAR(full.deformation, 0.0, 1e-12);
  EXPECT_NEAR(full.connectivity, 0.0, 1e-12);
  EXPECT_NEAR(full.split, 0.0, 1e-12);
}

TEST(Energy, WeightsOfTheCodeFormSumToOne) {
  const EnergyWeights w;
  EXPECT_NEAR(w.deformation / (w.deformation + w.connectivity + w.split), 0.5238, 1e-4);
  EXPECT_NEAR(w.connectivity / (w.deformation + w.connectivity + w.split), 0.2857, 1e-4);
  EXPECT_NEAR(w.split / (w.deformation + w.connectivity + w.split), 0.1905, 1e-4);
}

// Random candidate states: random group assignments (deform-to-fit + propagation, incl. splits and
// cuts) and random control perturbations; after every step the incremental energy must equal the
// oracle's.
void check_random_states(const StructureGraph& a, const StructureGraph& b, EnergyForm form, std::uint64_t seed) {
  const ShapeSamples s(a), t(b);
  const auto ctx = context_of(s, t, form);
  Rng rng(seed);
  EnergyScratch scratch;
  std::size_t checks = 0;
  for (int trial = 0; trial < 30; ++trial) {
    DeformedShape state(s);
    (void)evaluate_energy(ctx, state, scratch);
    std::vector<SearchGroupId> order = s.search_order();
    for (SearchGroupId g : order) {
      if (rng.chance(0.3)) {
        // Perturb a random unfixed part in place.
        const PartId p(static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(s.part_count()) - 1)));
        if (!state.is_fixed(p)) {
          for (Vec3& c : state.controls(static_cast<std::uint32_t>(p.index()), s.control_count(p)))
            c += Vec3(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
          state.mark_moved(p);
        }
      }
      const SearchGroupId tg(static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(t.groups().size()) - 1)));
      const SplitMode split = rng.chance(0.5) ? SplitMode::EqualLengthCut : SplitMode::Clone;
      apply_assignment(s, t, {g, tg, split}, state, true);
      const CorrespondenceEnergy inc_terms = evaluate_energy(ctx, state, scratch);
      const double inc = inc_terms.total;
      const CorrespondenceEnergy full = evaluate_energy_full(ctx, state);
      ASSERT_NEAR(inc, full.total, 1e-9) << "trial " << trial;
      ASSERT_NEAR(inc_terms.summed, full.summed, 1e-9) << "trial " << trial;
      if (form == EnergyForm::Thesis) {
        ASSERT_DOUBLE_EQ(full.summed, full.total);
      }
      ASSERT_TRUE(std::isfinite(inc));
      if (form == EnergyForm::Code) {
        ASSERT_GE(inc, 0.0);
        ASSERT_LE(inc, 1.0);
      }
      ++checks;
      // A copy continues incrementally from the copied caches.
      DeformedShape copy = state;
      const double again = evaluate_energy(ctx, copy, scratch).total;
      ASSERT_NEAR(again, full.total, 1e-9);
    }
  }
  EXPECT_GT(checks, 50u);
}

TEST(Energy, IncrementalEqualsFullOnRandomStatesChairToTable) {
  check_random_states(simple_chair(), simple_table(), EnergyForm::Code, 1);
}
TEST(Energy, IncrementalEqualsFullOnRandomStatesTableToChair) {
  check_random_states(simple_table(), simple_chair(), EnergyForm::Code, 2);
}
TEST(Energy, IncrementalEqualsFullOnRandomStatesThesisForm) {
  check_random_states(simple_chair(), simple_chair(), EnergyForm::Thesis, 3);
}

TEST(Energy, SplitSimilarityRules) {
  const ShapeSamples chair(simple_chair());
  const auto& groups = chair.groups();
  for (const SearchGroup& g : groups) {
    EXPECT_DOUBLE_EQ(split_similarity(g, nullptr, chair, chair), 1.0);
    EXPECT_DOUBLE_EQ(split_similarity(g, &g, chair, chair), 1.0);
  }
}

}  // namespace
}  // namespace topomorph
