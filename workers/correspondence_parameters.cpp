// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the canonical text of a CorrespondenceParameters.
#include "workers/correspondence_parameters.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <charconv>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

namespace topomorph::workers {
namespace {

const char* energy_form_name(EnergyForm form) {
  switch (form) {
    case EnergyForm::Code:
      return "code";
    case EnergyForm::Thesis:
      return "thesis";
  }
  return "unknown";
}

const char* solidity_name(SolidityForm form) {
  switch (form) {
    case SolidityForm::PcaFill:
      return "pca_fill";
    case SolidityForm::ConvexHull:
      return "convex_hull";
  }
  return "unknown";
}

const char* direction_rule_name(DirectionRule rule) {
  switch (rule) {
    case DirectionRule::SummedEnergy:
      return "summed_energy";
    case DirectionRule::LowerEnergy:
      return "lower_energy";
  }
  return "unknown";
}

const char* turn_test_name(TurnTest test) {
  switch (test) {
    case TurnTest::HeightProfile:
      return "height_profile";
    case TurnTest::ProfileThenChamfer:
      return "profile_then_chamfer";
    case TurnTest::Chamfer:
      return "chamfer";
  }
  return "unknown";
}

/// Collects key=value lines; sorted once at the end, so the order fields are added in is free.
class Lines {
 public:
  void add(std::string key, bool value) { lines_.emplace_back(std::move(key), value ? "true" : "false"); }
  void add(std::string key, const char* value) { lines_.emplace_back(std::move(key), value); }
  void add(std::string key, std::uint64_t value) { lines_.emplace_back(std::move(key), std::to_string(value)); }
  // Shortest round-trip text (to_chars without a precision): exact, and locale-independent
  // unlike printf or iostreams.
  void add(std::string key, double value) {
    std::array<char, 32> buf{};
    const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
    assert(ec == std::errc() && "32 chars hold any double");
    lines_.emplace_back(std::move(key), std::string(buf.data(), end));
  }

  [[nodiscard]] std::string text() && {
    std::sort(lines_.begin(), lines_.end());
    assert(std::adjacent_find(lines_.begin(), lines_.end(), [](const auto& a, const auto& b) { return a.first == b.first; }) ==
               lines_.end() &&
           "every key once");
    std::string out;
    for (const auto& [key, value] : lines_) out += key + "=" + value + "\n";
    return out;
  }

 private:
  std::vector<std::pair<std::string, std::string>> lines_;
};

void describe(Lines& l, const BaselineOptions& b) {
  l.add("baseline.similarity_threshold", b.similarity_threshold);
  l.add("baseline.tolerance", b.tolerance);
  l.add("baseline.small_shape_parts", std::uint64_t{b.small_shape_parts});
  l.add("baseline.require_same_kind", b.require_same_kind);
  l.add("baseline.align_by_symmetry", b.align_by_symmetry);
  l.add("baseline.choose_front_back", b.choose_front_back);
  l.add("baseline.shape_samples", std::uint64_t{b.shape_samples});
  l.add("baseline.reflection.angle_steps", std::uint64_t{b.reflection.angle_steps});
  l.add("baseline.reflection.symmetric_deviation", b.reflection.symmetric_deviation);
  l.add("baseline.reflection.tie_tolerance", b.reflection.tie_tolerance);
}

void describe(Lines& l, const GeoTopoOptions& g) {
  l.add("geotopo.search.local_width", std::uint64_t{g.search.local_width});
  l.add("geotopo.search.global_width", std::uint64_t{g.search.global_width});
  l.add("geotopo.search.use_gates", g.search.use_gates);
  l.add("geotopo.search.centre_gate", g.search.centre_gate);
  l.add("geotopo.search.increment_gate", g.search.increment_gate);
  l.add("geotopo.weights.deformation", g.weights.deformation);
  l.add("geotopo.weights.connectivity", g.weights.connectivity);
  l.add("geotopo.weights.split", g.weights.split);
  l.add("geotopo.energy_form", energy_form_name(g.energy_form));
  l.add("geotopo.solidity", solidity_name(g.solidity));
  l.add("geotopo.samples_per_direction", std::uint64_t{g.samples_per_direction});
  l.add("geotopo.use_symmetry", g.use_symmetry);
  l.add("geotopo.both_directions", g.both_directions);
  l.add("geotopo.direction_rule", direction_rule_name(g.direction_rule));
  l.add("geotopo.try_turn", g.try_turn);
  l.add("geotopo.align_reflection_planes", g.align_reflection_planes);
  l.add("geotopo.turn_by_alignment", g.turn_by_alignment);
  l.add("geotopo.turn_test", turn_test_name(g.turn_test));
  l.add("geotopo.turn_ambiguity", g.turn_ambiguity);
  l.add("geotopo.profile_bins", std::uint64_t{g.profile_bins});
  l.add("geotopo.expand_repeated_groups", g.expand_repeated_groups);
  l.add("geotopo.cover_distance", g.cover_distance);
  l.add("geotopo.sheet_splits_onto_arrays_only", g.sheet_splits_onto_arrays_only);
  l.add("geotopo.allow_equal_length_cuts", g.allow_equal_length_cuts);
  l.add("geotopo.max_cut_pieces", std::uint64_t{g.max_cut_pieces});
  l.add("geotopo.coarse_part_count", std::uint64_t{g.coarse_part_count});
  l.add("geotopo.incremental_energy", g.incremental_energy);
  l.add("geotopo.keep_deformed", g.keep_deformed);
}

}  // namespace

std::string describe_parameters(const CorrespondenceParameters& parameters) {
  Lines lines;
  lines.add("method", to_string(parameters.method));
  lines.add("seed", parameters.seed);
  describe(lines, parameters.baseline);
  describe(lines, parameters.geotopo);
  return std::move(lines).text();
}

}  // namespace topomorph::workers
