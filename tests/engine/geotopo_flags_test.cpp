// SPDX-License-Identifier: GPL-3.0-or-later
// engine/cli/geotopo_flags.h in process: each flag sets its field, bad values are usage errors
// naming the flag, and geotopo_flag_arguments() round-trips.
#include "engine/cli/geotopo_flags.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/geotopo/geotopo_option_table.h"
#include "workers/correspondence_parameters.h"

namespace topomorph {
namespace {

using engine::add_geotopo_flags;
using engine::geotopo_flag_arguments;

/// Parses `args` (without the program name) into fresh default options.
GeoTopoOptions parse(std::vector<std::string> args, engine::GeoTopoFlagSet set = {}) {
  CLI::App app("test");
  GeoTopoOptions options;
  add_geotopo_flags(&app, options, set);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last-first
  app.parse(reversed);
  return options;
}

std::string describe(const GeoTopoOptions& g) {
  workers::CorrespondenceParameters p;
  p.geotopo = g;
  return workers::describe_parameters(p);
}

TEST(GeoTopoFlags, NoFlagsKeepTheDefaults) { EXPECT_EQ(describe(parse({})), describe({})); }

TEST(GeoTopoFlags, EachFlagSetsItsField) {
  const GeoTopoOptions o = parse({"--beam-local",
                                  "3",
                                  "--beam-global",
                                  "7",
                                  "--no-gates",
                                  "--centre-gate",
                                  "0.4",
                                  "--increment-gate",
                                  "0.2",
                                  "--size-gate",
                                  "0.3",
                                  "--weight-deformation",
                                  "1",
                                  "--weight-connectivity",
                                  "0.5",
                                  "--weight-split",
                                  "0.3",
                                  "--energy-form",
                                  "thesis",
                                  "--solidity",
                                  "convex_hull",
                                  "--samples",
                                  "4",
                                  "--no-symmetry",
                                  "--one-direction",
                                  "--direction-rule",
                                  "lower_energy",
                                  "--no-turn",
                                  "--no-mirror-alignment",
                                  "--no-turn-test",
                                  "--turn-test",
                                  "chamfer",
                                  "--turn-ambiguity",
                                  "0.8",
                                  "--profile-bins",
                                  "5",
                                  "--turn-margin",
                                  "0.2",
                                  "--no-expand",
                                  "--position-pairing",
                                  "0.4",
                                  "--lone-part-array-reach",
                                  "0.2",
                                  "--cover-distance",
                                  "0.02",
                                  "--reflection-cover-distance",
                                  "0.03",
                                  "--keep-flat-pair-folds",
                                  "--any-sheet-split",
                                  "--no-cuts",
                                  "--max-cut-pieces",
                                  "4",
                                  "--coarse",
                                  "2",
                                  "--full-energy"});
  EXPECT_EQ(o.search.local_width, 3u);
  EXPECT_EQ(o.search.global_width, 7u);
  EXPECT_FALSE(o.search.use_gates);
  EXPECT_EQ(o.search.centre_gate, 0.4);
  EXPECT_EQ(o.search.increment_gate, 0.2);
  EXPECT_EQ(o.search.size_gate, 0.3);
  EXPECT_EQ(o.weights.deformation, 1.0);
  EXPECT_EQ(o.weights.connectivity, 0.5);
  EXPECT_EQ(o.weights.split, 0.3);
  EXPECT_EQ(o.samples_per_direction, 4u);
  EXPECT_EQ(o.energy_form, EnergyForm::Thesis);
  EXPECT_EQ(o.solidity, SolidityForm::ConvexHull);
  EXPECT_FALSE(o.use_symmetry);
  EXPECT_FALSE(o.both_directions);
  EXPECT_EQ(o.direction_rule, DirectionRule::LowerEnergy);
  EXPECT_FALSE(o.alignment.try_turn);
  EXPECT_FALSE(o.alignment.align_reflection_planes);
  EXPECT_FALSE(o.alignment.turn_by_alignment);
  EXPECT_EQ(o.alignment.turn_test, TurnTest::Chamfer);
  EXPECT_EQ(o.alignment.turn_ambiguity, 0.8);
  EXPECT_EQ(o.alignment.profile_bins, 5u);
  EXPECT_EQ(o.reporting.cover_distance, 0.02);
  EXPECT_EQ(o.alignment.turn_energy_margin, 0.2);
  EXPECT_EQ(o.reporting.reflection_cover_distance, 0.03);
  EXPECT_FALSE(o.reporting.expand_repeated_groups);
  EXPECT_EQ(o.reporting.position_pairing_tolerance, 0.4);
  EXPECT_EQ(o.reporting.lone_part_array_reach, 0.2);
  EXPECT_FALSE(o.reporting.drop_flat_pair_folds);
  EXPECT_FALSE(o.splits.sheet_splits_onto_arrays_only);
  EXPECT_FALSE(o.splits.allow_equal_length_cuts);
  EXPECT_EQ(o.splits.max_cut_pieces, 4u);
  EXPECT_EQ(o.coarse_part_count, 2u);
  EXPECT_FALSE(o.incremental_energy);
  // Every flagged field was set: the description differs from the default's in every line but
  // the one field without a flag (keep_deformed).
  std::size_t arguments = 0;
  visit_geotopo_fields([&arguments, &o](const OptionInfo& info, auto field) {
    using T = std::decay_t<decltype(field(o))>;
    if (!info.flag.empty()) arguments += std::is_same_v<T, bool> ? 1 : 2;  // a bool flag takes no value
  });
  EXPECT_EQ(geotopo_flag_arguments(o).size(), arguments);
  // Round trip through the argument form handed to child processes.
  EXPECT_EQ(describe(parse(geotopo_flag_arguments(o))), describe(o));
  EXPECT_TRUE(geotopo_flag_arguments({}).empty());
}

TEST(GeoTopoFlags, PresetsStartTheFlagsAndFlagsWinWhereverTheyStand) {
  EXPECT_EQ(describe(parse({"--preset", "thesis"})), describe(geotopo_preset(GeoTopoPreset::Thesis)));
  EXPECT_EQ(describe(parse({"--preset", "default"})), describe({}));
  const GeoTopoOptions thesis = geotopo_preset(GeoTopoPreset::Thesis);
  EXPECT_EQ(thesis.energy_form, EnergyForm::Thesis);
  EXPECT_EQ(thesis.reporting.cover_distance, 0.0);
  EXPECT_FALSE(thesis.search.use_gates);
  EXPECT_EQ(thesis.search.size_gate, 0.0);  // ours, on by default: off in the thesis method
  EXPECT_EQ(thesis.reporting.lone_part_array_reach, 0.0);
  // A flag before or after the preset changes only its field.
  for (const auto& args : std::vector<std::vector<std::string>>{{"--cover-distance", "0.03", "--preset", "thesis"},
                                                                {"--preset", "thesis", "--cover-distance", "0.03"}}) {
    GeoTopoOptions want = thesis;
    want.reporting.cover_distance = 0.03;
    EXPECT_EQ(describe(parse(args)), describe(want)) << args[0];
  }
  // "--flag=false" keeps the default, whatever the preset set.
  EXPECT_TRUE(parse({"--preset", "thesis", "--no-gates=false"}).search.use_gates);
  EXPECT_FALSE(parse({"--preset", "thesis"}).search.use_gates);
  EXPECT_THROW((void)parse({"--preset", "draft"}), CLI::ParseError);
  EXPECT_THROW((void)parse({"--energy-form", "sum"}), CLI::ParseError);
}

TEST(GeoTopoFlags, OutOfRangeValuesAreValidationErrorsNamingTheFlag) {
  const std::vector<std::vector<std::string>> bad = {
      {"--beam-local", "0"},       {"--beam-global", "0"}, {"--samples", "1"},   {"--cover-distance", "-0.1"},
      {"--cover-distance", "nan"}, {"--coarse", "-1"},     {"--beam-local", "x"}};
  for (const auto& args : bad) {
    try {
      (void)parse(args);
      ADD_FAILURE() << args[0] << " " << args[1] << " accepted";
    } catch (const CLI::ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(args[0]), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse({"--cover-distance", "0"}).reporting.cover_distance, 0.0);
  EXPECT_EQ(parse({"--samples", "2"}).samples_per_direction, 2u);
}

TEST(GeoTopoFlags, FullEnergyCanBeLeftToTheCommand) {
  EXPECT_THROW((void)parse({"--full-energy"}, {.full_energy = false}), CLI::ParseError);
}

}  // namespace
}  // namespace topomorph
