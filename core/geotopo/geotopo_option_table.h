// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: every GeoTopo option once more, with its key, CLI flag, help text, range and where its
// default comes from (thesis, the authors' code, or ours) — the one list that the stores'
// parameter records, the CLI flags, the quality program and the presets are generated from.
#pragma once

#include <array>
#include <concepts>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

#include "core/geotopo/geotopo_options.h"

namespace topomorph {

/// Where an option's default (or the option itself) comes from.
enum class OptionOrigin { Thesis, Code, Ours };

/// What describes one option besides its value.
struct OptionInfo {
  std::string_view key;   ///< the field path, e.g. "search.local_width" (stores prefix it with "geotopo.")
  std::string_view flag;  ///< the CLI flag, e.g. "--beam-local"; empty = no flag. A bool's flag sets the
                          ///< opposite of its default ("--no-gates"; "--no-gates=false" undoes it)
  std::string_view help;
  double minimum = 0;  ///< numbers: the smallest value accepted
  OptionOrigin origin = OptionOrigin::Ours;
};

/// The value names of the option enums, in declaration order (also their text in stores and flags).
template <class E>
struct EnumNames;
template <>
struct EnumNames<EnergyForm> {
  static constexpr std::array<std::pair<EnergyForm, std::string_view>, 2> values{
      {{EnergyForm::Code, "code"}, {EnergyForm::Thesis, "thesis"}}};
};
template <>
struct EnumNames<SolidityForm> {
  static constexpr std::array<std::pair<SolidityForm, std::string_view>, 2> values{
      {{SolidityForm::PcaFill, "pca_fill"}, {SolidityForm::ConvexHull, "convex_hull"}}};
};
template <>
struct EnumNames<DirectionRule> {
  static constexpr std::array<std::pair<DirectionRule, std::string_view>, 2> values{
      {{DirectionRule::SummedEnergy, "summed_energy"}, {DirectionRule::LowerEnergy, "lower_energy"}}};
};
template <>
struct EnumNames<TurnTest> {
  static constexpr std::array<std::pair<TurnTest, std::string_view>, 6> values{
      {{TurnTest::HeightProfile, "height_profile"},
       {TurnTest::ProfileThenChamfer, "profile_then_chamfer"},
       {TurnTest::Chamfer, "chamfer"},
       {TurnTest::Consensus, "consensus"},
       {TurnTest::GroupBoxes, "group_boxes"},
       {TurnTest::GroupBoxesFirst, "group_boxes_first"}}};
};

template <class E>
concept OptionEnum = requires {
  EnumNames<E>::values;
};

/// The text of an option enum value ("code", "pca_fill", ...).
template <OptionEnum E>
[[nodiscard]] constexpr std::string_view enum_name(E value) {
  for (const auto& [v, name] : EnumNames<E>::values)
    if (v == value) return name;
  return "unknown";
}

/// The value of an option enum's text, or nullopt.
template <OptionEnum E>
[[nodiscard]] constexpr std::optional<E> parse_enum(std::string_view text) {
  for (const auto& [v, name] : EnumNames<E>::values)
    if (name == text) return v;
  return std::nullopt;
}

/// Calls `visit(info, field)` for every GeoTopoOptions field, in declaration order, nested fields
/// by their path; `field` is an accessor, `field(options)` the field of any GeoTopoOptions (const
/// or not). Fields are bool, std::size_t, double or an OptionEnum. A field added to GeoTopoOptions
/// must be added here (a test counts them).
template <class Visitor>
void visit_geotopo_fields(Visitor&& visit) {
  using enum OptionOrigin;
  visit(
      OptionInfo{"search.local_width", "--beam-local", "Beam width k: children kept per expanded node (thesis §3.5)", 1, Thesis},
      [](auto& o) -> auto& { return o.search.local_width; });
  visit(
      OptionInfo{"search.global_width", "--beam-global",
                 "Beam width K: partial solutions kept per level, raised to the target's group count (thesis §3.5)", 1, Thesis},
      [](auto& o) -> auto& { return o.search.global_width; });
  visit(
      OptionInfo{"search.use_gates", "--no-gates",
                 "Candidate gates of the code: drop candidates whose group boxes lie apart or whose energy jumps", 0, Code},
      [](auto& o) -> auto& { return o.search.use_gates; });
  visit(
      OptionInfo{"search.centre_gate", "--centre-gate", "Largest distance of normalised group-box centres of a candidate", 0,
                 Code},
      [](auto& o) -> auto& { return o.search.centre_gate; });
  visit(
      OptionInfo{"search.increment_gate", "--increment-gate", "Largest energy increment of a kept candidate", 0, Code},
      [](auto& o) -> auto& { return o.search.increment_gate; });
  visit(
      OptionInfo{"search.size_gate", "--size-gate",
                 "Curves may not take curves whose mean member size differs by more than this ratio (smaller / larger); 0 = off",
                 0, Ours},
      [](auto& o) -> auto& { return o.search.size_gate; });
  visit(
      OptionInfo{"weights.deformation", "--weight-deformation", "Weight of Ed in the code's energy form", 0, Code},
      [](auto& o) -> auto& { return o.weights.deformation; });
  visit(
      OptionInfo{"weights.connectivity", "--weight-connectivity", "Weight of Ec (thesis §3.4.3: 0.6)", 0, Thesis},
      [](auto& o) -> auto& { return o.weights.connectivity; });
  visit(
      OptionInfo{"weights.split", "--weight-split", "Weight of Es (thesis §3.4.3: 0.4)", 0, Thesis},
      [](auto& o) -> auto& { return o.weights.split; });
  visit(
      OptionInfo{"energy_form", "--energy-form",
                 "code: one normalised norm per term, E in [0, 1]; thesis: Eq. 3.1, sums over contacts", 0, Code},
      [](auto& o) -> auto& { return o.energy_form; });
  visit(
      OptionInfo{"solidity", "--solidity",
                 "pca_fill: the code's PCA fill ratio; convex_hull: member hulls over the group hull (thesis §3.4)", 0, Code},
      [](auto& o) -> auto& { return o.solidity; });
  visit(
      OptionInfo{"samples_per_direction", "--samples", "Samples per direction e: e per curve, e × e per sheet (thesis §3.4.3)", 2,
                 Thesis},
      [](auto& o) -> auto& { return o.samples_per_direction; });
  visit(
      OptionInfo{"use_symmetry", "--no-symmetry",
                 "Search over symmetry-group nodes (thesis §3.3; off: Table 3.3 \"no symmetry\")", 0, Thesis},
      [](auto& o) -> auto& { return o.use_symmetry; });
  visit(
      OptionInfo{"both_directions", "--one-direction", "Also search target → source (thesis §3.5)", 0, Thesis},
      [](auto& o) -> auto& { return o.both_directions; });
  visit(
      OptionInfo{"direction_rule", "--direction-rule",
                 "summed_energy: the lower energy summed over the source's contacts (thesis §3.5); lower_energy: the code's", 0,
                 Thesis},
      [](auto& o) -> auto& { return o.direction_rule; });
  visit(
      OptionInfo{"alignment.try_turn", "--no-turn", "Also search with the target turned 180° about z (thesis §3.5)", 0, Thesis},
      [](auto& o) -> auto& { return o.alignment.try_turn; });
  visit(
      OptionInfo{"alignment.align_reflection_planes", "--no-mirror-alignment",
                 "Turn the target a quarter when the global mirror planes differ (thesis §3.5)", 0, Thesis},
      [](auto& o) -> auto& { return o.alignment.align_reflection_planes; });
  visit(
      OptionInfo{
          "alignment.turn_by_alignment", "--no-turn-test",
          "Search only the clearly better turn (group-box / silhouette / chamfer pre-test) instead of letting the energy decide",
          0, Ours},
      [](auto& o) -> auto& { return o.alignment.turn_by_alignment; });
  visit(
      OptionInfo{"alignment.turn_test", "--turn-test",
                 "The turn pre-test: group_boxes_first, height_profile, profile_then_chamfer, chamfer, consensus or group_boxes",
                 0, Ours},
      [](auto& o) -> auto& { return o.alignment.turn_test; });
  visit(
      OptionInfo{"alignment.turn_ambiguity", "--turn-ambiguity",
                 "A turn is clearly better when its distance is below this times the other's", 0, Ours},
      [](auto& o) -> auto& { return o.alignment.turn_ambiguity; });
  visit(
      OptionInfo{"alignment.profile_bins", "--profile-bins", "Bins per horizontal axis of the height-profile test", 1, Ours},
      [](auto& o) -> auto& { return o.alignment.profile_bins; });
  visit(
      OptionInfo{"alignment.turn_energy_margin", "--turn-margin",
                 "When the turn pre-test is ambiguous, a turned answer must beat the upright one's energy by this fraction", 0,
                 Ours},
      [](auto& o) -> auto& { return o.alignment.turn_energy_margin; });
  visit(
      OptionInfo{"reporting.expand_repeated_groups", "--no-expand",
                 "Report matched repeated arrays (bars, spokes, feet) member × member", 0, Ours},
      [](auto& o) -> auto& { return o.reporting.expand_repeated_groups; });
  visit(
      OptionInfo{"reporting.position_pairing_tolerance", "--position-pairing",
                 "Expanded arrays pair member to member when each lies within X member spacings of one counterpart "
                 "(< 0.5); 0 = always all × all",
                 0, Ours},
      [](auto& o) -> auto& { return o.reporting.position_pairing_tolerance; });
  visit(
      OptionInfo{"reporting.lone_part_array_reach", "--lone-part-array-reach",
                 "Do not report a single part paired with several members of an array when the nearest lies farther than X "
                 "times the parts' size; 0 = off",
                 0, Ours},
      [](auto& o) -> auto& { return o.reporting.lone_part_array_reach; });
  visit(
      OptionInfo{"reporting.cover_distance", "--cover-distance",
                 "Also match a target part left unmatched to the source part it lies on within X (unit height); 0 = off", 0,
                 Ours},
      [](auto& o) -> auto& { return o.reporting.cover_distance; });
  visit(
      OptionInfo{"reporting.reflection_cover_distance", "--reflection-cover-distance",
                 "Also match a part left unmatched onto a left / right pair (or its pair onto a single part) whose fold "
                 "onto the mirror plane lies on it within X (unit height); 0 = off",
                 0, Ours},
      [](auto& o) -> auto& { return o.reporting.reflection_cover_distance; });
  visit(
      OptionInfo{"reporting.drop_flat_pair_folds", "--keep-flat-pair-folds",
                 "Drop pairs that fold a flat left / right pair (stabilizers, wings) onto a narrow part on the mirror plane "
                 "(a fin)",
                 0, Ours},
      [](auto& o) -> auto& { return o.reporting.drop_flat_pair_folds; });
  visit(
      OptionInfo{"splits.sheet_splits_onto_arrays_only", "--any-sheet-split",
                 "A sheet splits onto several curves only when they are a translational array (the code: any group)", 0, Ours},
      [](auto& o) -> auto& { return o.splits.sheet_splits_onto_arrays_only; });
  visit(
      OptionInfo{"splits.allow_equal_length_cuts", "--no-cuts",
                 "One curve may split onto several curves as equal-length pieces (thesis §3.5)", 0, Thesis},
      [](auto& o) -> auto& { return o.splits.allow_equal_length_cuts; });
  visit(
      OptionInfo{"splits.max_cut_pieces", "--max-cut-pieces", "Equal-length cuts into at most this many pieces", 2, Ours},
      [](auto& o) -> auto& { return o.splits.max_cut_pieces; });
  visit(
      OptionInfo{"coarse_part_count", "--coarse",
                 "Coarse mode (thesis §3.6.1): match only the groups of the N largest source parts; 0 = off", 0, Thesis},
      [](auto& o) -> auto& { return o.coarse_part_count; });
  visit(
      OptionInfo{"incremental_energy", "--full-energy",
                 "Evaluate candidates incrementally (same energies to 1e-9; off: the full-recompute oracle, slower)", 0, Ours},
      [](auto& o) -> auto& { return o.incremental_energy; });
  visit(
      OptionInfo{"keep_deformed", "", "Keep the winning search's deformed source in the result", 0, Ours},
      [](auto& o) -> auto& { return o.keep_deformed; });
}

/// Calls `visit(info, value)` for every field of `o` (a GeoTopoOptions, const or not).
template <class Options, class Visitor>
requires std::same_as<std::remove_const_t<Options>, GeoTopoOptions>
void visit_geotopo_options(Options& o, Visitor&& visit) {
  visit_geotopo_fields([&](const OptionInfo& info, auto field) { visit(info, field(o)); });
}

/// Named option sets. Default: topomorph's matcher (code form of the energy, our alignment and
/// reporting heuristics). Thesis: the method as the thesis publishes it (Eq. 3.1 energy, hull
/// solidity, no candidate gates, every turn searched and the energy deciding, the search's matches
/// reported alone, sheets split onto any group).
enum class GeoTopoPreset { Default, Thesis };

[[nodiscard]] GeoTopoOptions geotopo_preset(GeoTopoPreset preset);
[[nodiscard]] const char* to_string(GeoTopoPreset preset);
/// "default" / "thesis"; nullopt otherwise.
[[nodiscard]] std::optional<GeoTopoPreset> parse_geotopo_preset(std::string_view text);

}  // namespace topomorph
