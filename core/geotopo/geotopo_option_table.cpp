// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the GeoTopo presets.
#include "core/geotopo/geotopo_option_table.h"

namespace topomorph {

GeoTopoOptions geotopo_preset(GeoTopoPreset preset) {
  GeoTopoOptions o;
  if (preset == GeoTopoPreset::Thesis) {
    o.search.use_gates = false;
    o.search.size_gate = 0.0;
    o.energy_form = EnergyForm::Thesis;
    o.solidity = SolidityForm::ConvexHull;
    o.direction_rule = DirectionRule::SummedEnergy;
    o.alignment.turn_by_alignment = false;
    o.reporting.expand_repeated_groups = false;
    o.reporting.lone_part_array_reach = 0.0;
    o.reporting.cover_distance = 0.0;
    o.reporting.reflection_cover_distance = 0.0;
    o.reporting.drop_flat_pair_folds = false;
    o.splits.sheet_splits_onto_arrays_only = false;
  }
  return o;
}

const char* to_string(GeoTopoPreset preset) { return preset == GeoTopoPreset::Thesis ? "thesis" : "default"; }

std::optional<GeoTopoPreset> parse_geotopo_preset(std::string_view text) {
  if (text == "default") return GeoTopoPreset::Default;
  if (text == "thesis") return GeoTopoPreset::Thesis;
  return std::nullopt;
}

}  // namespace topomorph
