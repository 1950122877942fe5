// SPDX-License-Identifier: GPL-3.0-or-later
// workers/correspondence_parameters.h: the canonical text is stable, complete and changes with
// every field.
#include "workers/correspondence_parameters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/geotopo/geotopo_option_table.h"

namespace topomorph {
namespace {

using workers::CorrespondenceParameters;
using workers::describe_parameters;

/// Converts to any field type; only used unevaluated, to count an aggregate's direct fields.
struct AnyField {
  template <class T>
  operator T() const;  // implicit on purpose: it must convert to whatever field it initialises
};

/// The number of direct fields of aggregate T: the most initializers T{...} accepts. Each AnyField
/// converts to the whole field it meets (a nested struct too), so braces are never elided.
template <class T, class... Fields>
constexpr std::size_t field_count() {
  if constexpr (requires { T{Fields{}..., AnyField{}}; })
    return field_count<T, Fields..., AnyField>();
  else
    return sizeof...(Fields);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The guard for new fields: describe_parameters must name every field of both options structs.
// When a field is added, these counts change and this test fails on purpose.
constexpr const char* kAddedField =
    "a field was added to (or removed from) this options struct: describe it in "
    "workers/correspondence_parameters.cpp, add it to EveryFieldChangesTheDescription below, and update this count";

TEST(CorrespondenceParameters, GuardsTheFieldsOfEveryOptionsStruct) {
  EXPECT_EQ(field_count<GeoTopoOptions>(), 14u) << "GeoTopoOptions: " << kAddedField;
  EXPECT_EQ(field_count<AlignmentOptions>(), 7u) << "AlignmentOptions: " << kAddedField;
  EXPECT_EQ(field_count<ReportingOptions>(), 6u) << "ReportingOptions: " << kAddedField;
  EXPECT_EQ(field_count<SplitOptions>(), 3u) << "SplitOptions: " << kAddedField;
  // The option table lists every leaf once: 14 direct fields, 5 of them structs of 6 + 3 + 7 + 6 + 3.
  std::size_t table = 0;
  visit_geotopo_fields([&table](const OptionInfo&, auto) { ++table; });
  EXPECT_EQ(table, 14u - 5u + 6u + 3u + 7u + 6u + 3u) << "core/geotopo/geotopo_option_table.h misses a field";
  EXPECT_EQ(field_count<BeamSearchOptions>(), 6u) << "BeamSearchOptions: " << kAddedField;
  EXPECT_EQ(field_count<EnergyWeights>(), 3u) << "EnergyWeights: " << kAddedField;
  EXPECT_EQ(field_count<BaselineOptions>(), 8u) << "BaselineOptions: " << kAddedField;
  EXPECT_EQ(field_count<VerticalReflectionOptions>(), 3u) << "VerticalReflectionOptions: " << kAddedField;
  EXPECT_EQ(field_count<CorrespondenceParameters>(), 4u) << "CorrespondenceParameters: " << kAddedField;
  // Sizes too: a field whose type changed (say, to an enum with a new meaning) may need a new text.
  EXPECT_EQ(sizeof(GeoTopoOptions), 208u) << "GeoTopoOptions: " << kAddedField << " (and its size)";
  EXPECT_EQ(sizeof(BaselineOptions), 64u) << "BaselineOptions: " << kAddedField << " (and its size)";
}

TEST(CorrespondenceParameters, DescriptionIsSortedKeyValueLines) {
  const std::string text = describe_parameters({});
  EXPECT_EQ(text, describe_parameters({}));
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const auto l = lines(text);
  EXPECT_TRUE(std::is_sorted(l.begin(), l.end()));
  std::set<std::string> keys;
  for (const std::string& line : l) {
    const auto eq = line.find('=');
    ASSERT_NE(eq, std::string::npos) << line;
    EXPECT_TRUE(keys.insert(line.substr(0, eq)).second) << "twice: " << line;
  }
  // method + seed + 10 baseline leaves + 34 GeoTopo leaves.
  EXPECT_EQ(l.size(), 46u) << text;
  // Values follow the options' defaults (which the matcher's authors may retune), so the numbers
  // below are read from a changed copy rather than assumed.
  CorrespondenceParameters p;
  p.geotopo.search.local_width = 3;
  p.geotopo.reporting.cover_distance = 0.25;
  p.geotopo.weights.deformation = 1.1;
  p.geotopo.energy_form = EnergyForm::Thesis;
  p.geotopo.solidity = SolidityForm::ConvexHull;
  p.geotopo.alignment.turn_test = TurnTest::HeightProfile;
  p.geotopo.use_symmetry = false;
  p.baseline.reflection.angle_steps = 91;
  p.method = workers::MatchMethod::Baseline;
  p.seed = 12;
  const auto c = lines(describe_parameters(p));
  for (const char* expected :
       {"method=baseline", "seed=12", "geotopo.search.local_width=3", "geotopo.reporting.cover_distance=0.25",
        "geotopo.weights.deformation=1.1", "geotopo.energy_form=thesis", "geotopo.solidity=convex_hull",
        "geotopo.alignment.turn_test=height_profile", "geotopo.use_symmetry=false", "baseline.reflection.angle_steps=91"})
    EXPECT_NE(std::find(c.begin(), c.end(), expected), c.end()) << expected << " not in\n" << describe_parameters(p);
  EXPECT_NE(std::find(l.begin(), l.end(), "method=geotopo"), l.end()) << text;
}

// Stores written before the size gate and the array guard existed lack their keys and were computed
// with both off: a run asking for them off must describe itself as those stores did.
TEST(CorrespondenceParameters, KeysAddedLaterAreLeftOutAtTheValueTheirAbsenceMeant) {
  const auto defaults = lines(describe_parameters({}));
  CorrespondenceParameters p;
  p.geotopo.search.size_gate = 0.0;
  p.geotopo.reporting.lone_part_array_reach = 0.0;
  std::vector<std::string> expected;
  for (const std::string& line : defaults)
    if (!line.starts_with("geotopo.search.size_gate=") && !line.starts_with("geotopo.reporting.lone_part_array_reach="))
      expected.push_back(line);
  ASSERT_EQ(expected.size(), defaults.size() - 2) << "the defaults describe both keys";
  EXPECT_EQ(lines(describe_parameters(p)), expected);
  // Any other value is described, so a store made without the key refuses it.
  p.geotopo.search.size_gate = 0.25;
  EXPECT_NE(describe_parameters(p).find("geotopo.search.size_gate=0.25\n"), std::string::npos);
}

TEST(CorrespondenceParameters, NumbersAreExact) {
  CorrespondenceParameters p;
  p.geotopo.reporting.cover_distance = 0.1 + 0.2;
  p.seed = 18446744073709551615ULL;
  const std::string text = describe_parameters(p);
  EXPECT_NE(text.find("geotopo.reporting.cover_distance=0.30000000000000004\n"), std::string::npos) << text;
  EXPECT_NE(text.find("seed=18446744073709551615\n"), std::string::npos) << text;
}

TEST(CorrespondenceParameters, EveryFieldChangesTheDescription) {
  using Change = std::pair<const char*, std::function<void(CorrespondenceParameters&)>>;
  const std::vector<Change> changes = {
      {"method", [](auto& p) { p.method = workers::MatchMethod::Baseline; }},
      {"seed", [](auto& p) { p.seed = 1; }},
      {"baseline.similarity_threshold", [](auto& p) { p.baseline.similarity_threshold = 0.4; }},
      {"baseline.tolerance", [](auto& p) { p.baseline.tolerance = 0.0; }},
      {"baseline.small_shape_parts", [](auto& p) { p.baseline.small_shape_parts = 2; }},
      {"baseline.require_same_kind", [](auto& p) { p.baseline.require_same_kind = true; }},
      {"baseline.align_by_symmetry", [](auto& p) { p.baseline.align_by_symmetry = false; }},
      {"baseline.choose_front_back", [](auto& p) { p.baseline.choose_front_back = false; }},
      {"baseline.shape_samples", [](auto& p) { p.baseline.shape_samples = 7; }},
      {"baseline.reflection.angle_steps", [](auto& p) { p.baseline.reflection.angle_steps = 45; }},
      {"baseline.reflection.symmetric_deviation", [](auto& p) { p.baseline.reflection.symmetric_deviation = 0.06; }},
      {"baseline.reflection.tie_tolerance", [](auto& p) { p.baseline.reflection.tie_tolerance = 0.02; }},
      {"geotopo.search.local_width", [](auto& p) { p.geotopo.search.local_width = 5; }},
      {"geotopo.search.global_width", [](auto& p) { p.geotopo.search.global_width = 21; }},
      {"geotopo.search.use_gates", [](auto& p) { p.geotopo.search.use_gates = false; }},
      {"geotopo.search.centre_gate", [](auto& p) { p.geotopo.search.centre_gate = 0.6; }},
      {"geotopo.search.increment_gate", [](auto& p) { p.geotopo.search.increment_gate = 0.31; }},
      {"geotopo.search.size_gate", [](auto& p) { p.geotopo.search.size_gate = 0.5; }},
      {"geotopo.weights.deformation", [](auto& p) { p.geotopo.weights.deformation = 1.0; }},
      {"geotopo.weights.connectivity", [](auto& p) { p.geotopo.weights.connectivity = 0.5; }},
      {"geotopo.weights.split", [](auto& p) { p.geotopo.weights.split = 0.3; }},
      {"geotopo.energy_form", [](auto& p) { p.geotopo.energy_form = EnergyForm::Thesis; }},
      {"geotopo.solidity", [](auto& p) { p.geotopo.solidity = SolidityForm::ConvexHull; }},
      {"geotopo.samples_per_direction", [](auto& p) { p.geotopo.samples_per_direction = 5; }},
      {"geotopo.use_symmetry", [](auto& p) { p.geotopo.use_symmetry = false; }},
      {"geotopo.both_directions", [](auto& p) { p.geotopo.both_directions = false; }},
      {"geotopo.direction_rule",
       [](auto& p) {
         p.geotopo.direction_rule =
             p.geotopo.direction_rule == DirectionRule::LowerEnergy ? DirectionRule::SummedEnergy : DirectionRule::LowerEnergy;
       }},
      {"geotopo.alignment.try_turn", [](auto& p) { p.geotopo.alignment.try_turn = false; }},
      {"geotopo.alignment.align_reflection_planes", [](auto& p) { p.geotopo.alignment.align_reflection_planes = false; }},
      {"geotopo.alignment.turn_by_alignment", [](auto& p) { p.geotopo.alignment.turn_by_alignment = false; }},
      {"geotopo.alignment.turn_test", [](auto& p) { p.geotopo.alignment.turn_test = TurnTest::Chamfer; }},
      {"geotopo.alignment.turn_ambiguity", [](auto& p) { p.geotopo.alignment.turn_ambiguity = 0.8; }},
      {"geotopo.alignment.profile_bins", [](auto& p) { p.geotopo.alignment.profile_bins = 9; }},
      {"geotopo.alignment.turn_energy_margin", [](auto& p) { p.geotopo.alignment.turn_energy_margin = 0.3; }},
      {"geotopo.reporting.expand_repeated_groups", [](auto& p) { p.geotopo.reporting.expand_repeated_groups = false; }},
      {"geotopo.reporting.position_pairing_tolerance", [](auto& p) { p.geotopo.reporting.position_pairing_tolerance = 0.4; }},
      {"geotopo.reporting.lone_part_array_reach", [](auto& p) { p.geotopo.reporting.lone_part_array_reach = 0.2; }},
      {"geotopo.reporting.cover_distance", [](auto& p) { p.geotopo.reporting.cover_distance = 0.02; }},
      {"geotopo.reporting.reflection_cover_distance", [](auto& p) { p.geotopo.reporting.reflection_cover_distance = 0.02; }},
      {"geotopo.reporting.drop_flat_pair_folds", [](auto& p) { p.geotopo.reporting.drop_flat_pair_folds = false; }},
      {"geotopo.splits.sheet_splits_onto_arrays_only", [](auto& p) { p.geotopo.splits.sheet_splits_onto_arrays_only = false; }},
      {"geotopo.splits.allow_equal_length_cuts", [](auto& p) { p.geotopo.splits.allow_equal_length_cuts = false; }},
      {"geotopo.splits.max_cut_pieces", [](auto& p) { p.geotopo.splits.max_cut_pieces = 5; }},
      {"geotopo.coarse_part_count", [](auto& p) { p.geotopo.coarse_part_count = 3; }},
      {"geotopo.incremental_energy", [](auto& p) { p.geotopo.incremental_energy = false; }},
      {"geotopo.keep_deformed", [](auto& p) { p.geotopo.keep_deformed = false; }},
  };
  const auto base = lines(describe_parameters({}));
  ASSERT_EQ(changes.size(), base.size()) << "one change per described field";
  std::set<std::string> seen{describe_parameters({})};
  for (const auto& [key, change] : changes) {
    CorrespondenceParameters p;
    change(p);
    const std::string text = describe_parameters(p);
    EXPECT_TRUE(seen.insert(text).second) << key << ": the description did not change";
    // Exactly the one line of that key differs.
    const auto now = lines(text);
    ASSERT_EQ(now.size(), base.size()) << key;
    std::vector<std::string> differing;
    for (std::size_t k = 0; k < now.size(); ++k)
      if (now[k] != base[k]) differing.push_back(now[k]);
    ASSERT_EQ(differing.size(), 1u) << key << "\n" << text;
    EXPECT_EQ(differing[0].substr(0, differing[0].find('=')), key) << differing[0];
  }
}

}  // namespace
}  // namespace topomorph
