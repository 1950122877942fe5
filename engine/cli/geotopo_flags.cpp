// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the GeoTopo matcher flags, generated from the option table
// (core/geotopo/geotopo_option_table.h).
#include "engine/cli/geotopo_flags.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <type_traits>

#include "core/geotopo/geotopo_option_table.h"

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

const char* origin_tag(OptionOrigin origin) {
  switch (origin) {
    case OptionOrigin::Thesis:
      return "[thesis]";
    case OptionOrigin::Code:
      return "[code]";
    case OptionOrigin::Ours:
      return "[ours]";
  }
  return "";
}

template <class T>
std::string text_of(const T& value) {
  if constexpr (std::is_same_v<T, bool>)
    return value ? "true" : "false";
  else if constexpr (std::is_same_v<T, double>)
    return number(value);
  else if constexpr (std::is_same_v<T, std::size_t>)
    return std::to_string(value);
  else
    return std::string(enum_name(value));
}

/// What the parse collects before it is resolved: the preset, then the flags given on top of it.
struct Staging {
  std::string preset = "default";
  GeoTopoOptions values;                                    ///< each number flag's parsed value
  std::map<std::string, bool> active;                       ///< bool flags: the value the flag was given
  std::map<std::string, std::string> enums;                 ///< enum flags: the name given
  std::vector<std::function<void(GeoTopoOptions&)>> apply;  ///< each flag that was given, applied to the preset
};

}  // namespace

void add_geotopo_flags(CLI::App* cmd, GeoTopoOptions& options, GeoTopoFlagSet set) {
  auto staging = std::make_shared<Staging>();
  CLI::App* g = cmd->add_option_group(
      "GeoTopo",
      "GeoTopo matcher options (thesis §3.4–3.5; defaults after = are --preset default's; [thesis], [code] or [ours] "
      "says where each comes from)");
  g->add_option("--preset", staging->preset,
                "Option set the flags below start from: default (topomorph's matcher) or thesis (the method as the thesis "
                "publishes it: Eq. 3.1 energy, hull solidity, no gates, the energy decides the turn, the search's matches only)")
      ->check(CLI::IsMember({"default", "thesis"}))
      ->capture_default_str();
  const GeoTopoOptions defaults{};
  std::vector<std::function<void(GeoTopoOptions&)>> appliers;
  visit_geotopo_fields([&](const OptionInfo& info, auto field) {
    using T = std::decay_t<decltype(field(staging->values))>;
    if (info.flag.empty()) return;
    if (info.key == "incremental_energy" && !set.full_energy) return;
    const std::string key(info.key), flag(info.flag), help = std::string(info.help) + " " + origin_tag(info.origin);
    const T default_value = field(defaults);
    CLI::Option* opt = nullptr;
    std::function<void(GeoTopoOptions&)> apply;
    Staging* st = staging.get();  // owned by the callback below, which outlives every apply
    if constexpr (std::is_same_v<T, bool>) {
      opt = g->add_flag(flag, st->active[key],
                        help + fmt::format(" (default {}; the flag sets {})", text_of(default_value), text_of(!default_value)));
      // The flag sets the opposite of the default; "--flag=false" keeps the default.
      apply = [st, key, field, default_value](GeoTopoOptions& o) { field(o) = st->active[key] ? !default_value : default_value; };
    } else if constexpr (std::is_same_v<T, std::size_t> || std::is_same_v<T, double>) {
      opt = g->add_option(flag, field(st->values), help + fmt::format(" (≥ {})", number(info.minimum)))
                ->check(at_least(info.minimum))
                ->capture_default_str();
      apply = [st, field](GeoTopoOptions& o) { field(o) = field(st->values); };
    } else {
      std::vector<std::string> names;
      for (const auto& [v, name] : EnumNames<T>::values) names.emplace_back(name);
      st->enums[key] = std::string(enum_name(default_value));
      opt = g->add_option(flag, st->enums[key], help)->check(CLI::IsMember(names))->capture_default_str();
      apply = [st, key, field](GeoTopoOptions& o) { field(o) = *parse_enum<T>(st->enums[key]); };
    }
    appliers.push_back([opt, apply](GeoTopoOptions& o) {
      if (opt->count() > 0) apply(o);
    });
  });
  staging->apply = std::move(appliers);
  // Resolved once the subcommand's arguments are parsed: the preset first, then every flag given,
  // wherever it stood on the command line.
  cmd->parse_complete_callback([staging, &options] {
    GeoTopoOptions resolved = geotopo_preset(*parse_geotopo_preset(staging->preset));
    for (const auto& apply : staging->apply) apply(resolved);
    options = resolved;
  });
}

std::vector<std::string> geotopo_flag_arguments(const GeoTopoOptions& o) {
  const GeoTopoOptions d{};
  std::vector<std::string> args;
  visit_geotopo_fields([&](const OptionInfo& info, auto field) {
    using T = std::decay_t<decltype(field(o))>;
    if (info.flag.empty() || text_of(field(o)) == text_of(field(d))) return;
    args.emplace_back(info.flag);  // a bool differing from its default is what its flag sets
    if constexpr (!std::is_same_v<T, bool>) args.push_back(text_of(field(o)));
  });
  return args;
}

}  // namespace topomorph::engine
