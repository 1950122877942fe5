// SPDX-License-Identifier: GPL-3.0-or-later
// engine/cli/geotopo_flags.h in process: each flag sets its field, bad values are usage errors
// naming the flag, and geotopo_flag_arguments() round-trips.
#include "engine/cli/geotopo_flags.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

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
  const GeoTopoOptions o = parse({"--beam-local", "3", "--beam-global", "7", "--no-gates", "--samples", "4", "--thesis-energy",
                                  "--hull-solidity", "--no-symmetry", "--one-direction", "--lower-energy-direction", "--no-turn", "--no-turn-test",
                                  "--cover-distance", "0.02", "--no-expand", "--any-sheet-split", "--coarse", "2", "--full-energy"});
  EXPECT_EQ(o.search.local_width, 3u);
  EXPECT_EQ(o.search.global_width, 7u);
  EXPECT_FALSE(o.search.use_gates);
  EXPECT_EQ(o.samples_per_direction, 4u);
  EXPECT_EQ(o.energy_form, EnergyForm::Thesis);
  EXPECT_EQ(o.solidity, SolidityForm::ConvexHull);
  EXPECT_FALSE(o.use_symmetry);
  EXPECT_FALSE(o.both_directions);
  EXPECT_EQ(o.direction_rule, DirectionRule::LowerEnergy);
  EXPECT_FALSE(o.try_turn);
  EXPECT_FALSE(o.turn_by_alignment);
  EXPECT_EQ(o.cover_distance, 0.02);
  EXPECT_FALSE(o.expand_repeated_groups);
  EXPECT_FALSE(o.sheet_splits_onto_arrays_only);
  EXPECT_EQ(o.coarse_part_count, 2u);
  EXPECT_FALSE(o.incremental_energy);
  // Round trip through the argument form handed to child processes.
  EXPECT_EQ(describe(parse(geotopo_flag_arguments(o))), describe(o));
  EXPECT_TRUE(geotopo_flag_arguments({}).empty());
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
  EXPECT_EQ(parse({"--cover-distance", "0"}).cover_distance, 0.0);
  EXPECT_EQ(parse({"--samples", "2"}).samples_per_direction, 2u);
}

TEST(GeoTopoFlags, FullEnergyCanBeLeftToTheCommand) {
  EXPECT_THROW((void)parse({"--full-energy"}, {.full_energy = false}), CLI::ParseError);
}

}  // namespace
}  // namespace topomorph
