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

#include "core/geotopo/geotopo_option_table.h"

namespace topomorph::workers {
namespace {

/// Keys the description gained after stores were written without them, each with the value that
/// reproduces what those stores were computed with: at that value the line is left out, so such a
/// store resumes when a run asks for its behaviour (and its parameters text stays as it was).
constexpr std::array<std::pair<std::string_view, std::string_view>, 2> kKeysAddedLater{{
    {"geotopo.reporting.lone_part_array_reach", "0"},  // the array guard, off
    {"geotopo.search.size_gate", "0"},                 // the size gate, off
}};

/// Collects key=value lines; sorted once at the end, so the order fields are added in is free.
class Lines {
 public:
  void add(std::string key, bool value) { lines_.emplace_back(std::move(key), value ? "true" : "false"); }
  void add(std::string key, const char* value) { lines_.emplace_back(std::move(key), value); }
  void add(std::string key, std::string_view value) { lines_.emplace_back(std::move(key), std::string(value)); }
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
    for (const auto& line : lines_) {
      const bool as_before =
          std::find(kKeysAddedLater.begin(), kKeysAddedLater.end(),
                    std::pair<std::string_view, std::string_view>(line.first, line.second)) != kKeysAddedLater.end();
      if (!as_before) out += line.first + "=" + line.second + "\n";
    }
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
  visit_geotopo_options(g, [&l](const OptionInfo& info, const auto& value) {
    using T = std::decay_t<decltype(value)>;
    const std::string key = "geotopo." + std::string(info.key);
    if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, double>)
      l.add(key, value);
    else if constexpr (std::is_same_v<T, std::size_t>)
      l.add(key, std::uint64_t{value});
    else
      l.add(key, enum_name(value));
  });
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
