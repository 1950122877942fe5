// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the original correspondence.txt.
#include "storage/correspondence_txt.h"

#include <string>

#include "core/common/errors.h"
#include "storage/file_util.h"
#include "storage/text_parse.h"

namespace topomorph::storage {

std::vector<NamedPartMatch> parse_correspondence_txt(std::string_view text, std::string_view name) {
  const std::size_t eol = std::min(text.find('\n'), text.size());
  const std::string_view header = text.substr(0, eol);
  const bool has_score = header.find("Score") != std::string_view::npos;
  std::vector<long long> counts;
  for (std::string_view token : detail::split_whitespace(header))
    if (const auto n = detail::parse_integer(token)) counts.push_back(*n);
  if (counts.empty()) throw FormatError(std::string(name) + ":1: header has no record count");

  const auto tokens = detail::split_whitespace(text.substr(eol));
  std::size_t at = 0;
  auto next = [&](const std::string& what, long long record) -> std::string_view {
    if (at >= tokens.size())
      throw FormatError(std::string(name) + ": record " + std::to_string(record + 1) + ": file ends where " + what +
                        " was expected");
    return tokens[at++];
  };
  auto names = [&](long long record, const char* side) {
    const std::string_view count_text = next(std::string(side) + " part count", record);
    const auto k = detail::parse_integer(count_text);
    if (!k || *k == 0 || *k > 100000)
      throw FormatError(std::string(name) + ": record " + std::to_string(record + 1) + ": " + side + " count '" +
                        std::string(count_text) + "' is not a positive integer");
    std::vector<std::string> out;
    for (long long i = 0; i < *k; ++i) out.emplace_back(next(std::string(side) + " part name", record));
    return out;
  };

  std::vector<NamedPartMatch> matches;
  for (long long r = 0; r < counts[0]; ++r) {
    NamedPartMatch m;
    m.source = names(r, "source");
    m.target = names(r, "target");
    if (has_score) {
      const std::string_view score = next("score", r);
      if (!detail::parse_double(score))
        throw FormatError(std::string(name) + ": record " + std::to_string(r + 1) + ": score '" + std::string(score) +
                          "' is not a number");
    }
    matches.push_back(std::move(m));
  }
  if (counts.size() >= 3) {
    for (long long i = 0; i < counts[1] + counts[2]; ++i) {
      const std::string_view index = next("an unmatched node index", counts[0]);
      if (!detail::parse_integer(index))
        throw FormatError(std::string(name) + ": unmatched node index '" + std::string(index) + "' is not an integer");
    }
  }
  if (at != tokens.size())
    throw FormatError(std::string(name) + ": " + std::to_string(tokens.size() - at) + " unexpected token(s) after the " +
                      std::to_string(counts[0]) + " records, starting at '" + std::string(tokens[at]) + "'");
  return matches;
}

std::vector<NamedPartMatch> read_correspondence_txt(const std::filesystem::path& path) {
  return parse_correspondence_txt(read_file(path), path.string());
}

}  // namespace topomorph::storage
