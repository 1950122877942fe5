// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the GeoTopo matcher flags.
#include "engine/cli/geotopo_flags.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>

namespace topomorph::engine {
namespace {

/// A check that the number is finite and at least `min`; CLI11 prefixes the message with the
/// flag's name ("--samples: must be at least 2, got 1"). No description: the help text states the
/// range, which reads better than CLI11's "TYPE:description" column.
CLI::Validator at_least(double min) {
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        double value = 0.0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (ec != std::errc() || end != text.data() + text.size()) return "not a number: " + text;
        if (!std::isfinite(value) || value < min) return fmt::format("must be at least {}, got {}", min, text);
        return {};
      },
      std::string());
}

std::string number(double value) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return ec == std::errc() ? std::string(buf, end) : fmt::format("{}", value);
}

}  // namespace

void add_geotopo_flags(CLI::App* cmd, GeoTopoOptions& o, GeoTopoFlagSet set) {
  CLI::App* g = cmd->add_option_group("GeoTopo", "GeoTopo matcher options (thesis §3.4–3.5; defaults after =)");
  g->add_option("--beam-local", o.search.local_width, "Beam width k ≥ 1: children kept per expanded node")
      ->type_name("k")
      ->check(at_least(1))
      ->capture_default_str();
  g->add_option("--beam-global", o.search.global_width,
                "Beam width K ≥ 1: partial solutions kept per level (raised to the target's group count)")
      ->type_name("K")
      ->check(at_least(1))
      ->capture_default_str();
  g->add_flag_callback(
      "--no-gates", [&o] { o.search.use_gates = false; }, "Keep every candidate (no centre-distance or energy-increment gate)");
  g->add_option("--samples", o.samples_per_direction, "Samples per direction, e ≥ 2: e per curve, e×e per sheet")
      ->type_name("e")
      ->check(at_least(2))
      ->capture_default_str();
  g->add_flag_callback(
      "--thesis-energy", [&o] { o.energy_form = EnergyForm::Thesis; },
      "Energy of thesis Eq. 3.1 (sums over edges) instead of the code's normalised form");
  g->add_flag_callback(
      "--hull-solidity", [&o] { o.solidity = SolidityForm::ConvexHull; },
      "Group solidity from convex hulls (thesis §3.4) instead of the code's PCA fill ratio");
  g->add_flag_callback(
      "--no-symmetry", [&o] { o.use_symmetry = false; },
      "Every part its own node, no symmetry-group nodes (thesis Table 3.3, \"no symmetry\")");
  g->add_flag_callback(
      "--one-direction", [&o] { o.both_directions = false; }, "Search source → target only (no backward search)");
  g->add_flag_callback(
      "--lower-energy-direction", [&o] { o.direction_rule = DirectionRule::LowerEnergy; },
      "Return the direction with the lower energy (the code's rule) instead of the lower energy summed over the source's "
      "contacts (the thesis' rule)");
  g->add_flag_callback(
      "--no-turn", [&o] { o.try_turn = false; }, "Never try the target turned 180° about z");
  g->add_flag_callback(
      "--no-turn-test", [&o] { o.turn_by_alignment = false; },
      "Search both turns and let the energy decide (no silhouette/chamfer pre-test)");
  g->add_option("--cover-distance", o.cover_distance,
                "Also match a target part left unmatched to the source part it lies on within X ≥ 0 (unit height); 0 = off")
      ->type_name("X")
      ->check(at_least(0))
      ->capture_default_str();
  g->add_flag_callback(
      "--no-expand", [&o] { o.expand_repeated_groups = false; }, "Do not report matched repeated groups member × member");
  g->add_flag_callback(
      "--any-sheet-split", [&o] { o.sheet_splits_onto_arrays_only = false; },
      "Let one sheet split onto any group of curves (the code), not only onto a translational array");
  g->add_option("--coarse", o.coarse_part_count,
                "Coarse mode (thesis §3.6.1): match only the groups of the N largest source parts; 0 = off")
      ->type_name("N")
      ->check(at_least(0))
      ->capture_default_str();
  if (set.full_energy)
    g->add_flag_callback(
        "--full-energy", [&o] { o.incremental_energy = false; },
        "Recompute the whole energy per candidate (the reference oracle; slower)");
}

std::vector<std::string> geotopo_flag_arguments(const GeoTopoOptions& o) {
  const GeoTopoOptions d{};
  std::vector<std::string> a;
  const auto value = [&a](const char* flag, std::string text) {
    a.emplace_back(flag);
    a.push_back(std::move(text));
  };
  if (o.search.local_width != d.search.local_width) value("--beam-local", std::to_string(o.search.local_width));
  if (o.search.global_width != d.search.global_width) value("--beam-global", std::to_string(o.search.global_width));
  if (!o.search.use_gates && d.search.use_gates) a.emplace_back("--no-gates");
  if (o.samples_per_direction != d.samples_per_direction) value("--samples", std::to_string(o.samples_per_direction));
  if (o.energy_form == EnergyForm::Thesis && d.energy_form != EnergyForm::Thesis) a.emplace_back("--thesis-energy");
  if (o.solidity == SolidityForm::ConvexHull && d.solidity != SolidityForm::ConvexHull) a.emplace_back("--hull-solidity");
  if (!o.use_symmetry && d.use_symmetry) a.emplace_back("--no-symmetry");
  if (!o.both_directions && d.both_directions) a.emplace_back("--one-direction");
  if (o.direction_rule == DirectionRule::LowerEnergy && d.direction_rule != DirectionRule::LowerEnergy)
    a.emplace_back("--lower-energy-direction");
  if (!o.try_turn && d.try_turn) a.emplace_back("--no-turn");
  if (!o.turn_by_alignment && d.turn_by_alignment) a.emplace_back("--no-turn-test");
  if (o.cover_distance != d.cover_distance) value("--cover-distance", number(o.cover_distance));
  if (!o.expand_repeated_groups && d.expand_repeated_groups) a.emplace_back("--no-expand");
  if (!o.sheet_splits_onto_arrays_only && d.sheet_splits_onto_arrays_only) a.emplace_back("--any-sheet-split");
  if (o.coarse_part_count != d.coarse_part_count) value("--coarse", std::to_string(o.coarse_part_count));
  if (!o.incremental_energy && d.incremental_energy) a.emplace_back("--full-energy");
  return a;
}

}  // namespace topomorph::engine
