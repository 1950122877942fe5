// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: OFF meshes.
#include "storage/off_io.h"

#include <string>
#include <vector>

#include "core/common/errors.h"
#include "storage/file_util.h"
#include "storage/text_parse.h"

namespace topomorph::storage {

TriangleMesh parse_off(std::string_view text, std::string_view name) {
  // Meaningful lines (comments and blank lines dropped), each with its line number.
  std::vector<std::pair<std::size_t, std::vector<std::string_view>>> lines;
  std::size_t pos = 0, line_no = 0;
  while (pos <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    auto tokens = detail::split_whitespace(line);
    if (!tokens.empty()) lines.emplace_back(line_no, std::move(tokens));
    if (eol == text.size()) break;
  }
  auto fail = [&](std::size_t at, const std::string& what) {
    return FormatError(std::string(name) + ":" + std::to_string(at) + ": " + what);
  };
  if (lines.empty()) throw FormatError(std::string(name) + ": empty OFF file");

  std::size_t next = 0;
  auto& first = lines[0].second;
  const std::string_view keyword = first[0];
  if (!keyword.ends_with("OFF")) throw fail(lines[0].first, "not an OFF file (no OFF keyword)");
  if (keyword.find('4') != std::string_view::npos || keyword.find("ST") != std::string_view::npos || keyword.starts_with("n"))
    throw fail(lines[0].first, "'" + std::string(keyword) + "' variants are not supported (3-D OFF, COFF, NOFF, CNOFF only)");
  std::vector<std::string_view> counts(first.begin() + 1, first.end());
  ++next;
  if (counts.empty()) {
    if (next >= lines.size()) throw fail(lines[0].first, "missing vertex and face counts");
    counts = lines[next].second;
    ++next;
  }
  if (counts.size() < 2) throw fail(lines[next - 1].first, "expected 'nv nf ne' counts");
  const auto nv = detail::parse_integer(counts[0]), nf = detail::parse_integer(counts[1]);
  if (!nv || !nf) throw fail(lines[next - 1].first, "vertex and face counts must be non-negative integers");

  TriangleMesh mesh;
  for (long long i = 0; i < *nv; ++i, ++next) {
    if (next >= lines.size())
      throw FormatError(std::string(name) + ": ends after " + std::to_string(i) + " of " + std::to_string(*nv) + " vertices");
    const auto& [at, t] = lines[next];
    if (t.size() < 3) throw fail(at, "vertex needs 3 coordinates");
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      const auto value = detail::parse_double(t[static_cast<std::size_t>(k)]);
      if (!value) throw fail(at, "vertex coordinate '" + std::string(t[static_cast<std::size_t>(k)]) + "' is not a number");
      p[k] = *value;
    }
    if (!p.allFinite()) throw fail(at, "vertex coordinate is not finite");
    mesh.vertices.push_back(p);
  }
  for (long long i = 0; i < *nf; ++i, ++next) {
    if (next >= lines.size())
      throw FormatError(std::string(name) + ": ends after " + std::to_string(i) + " of " + std::to_string(*nf) + " faces");
    const auto& [at, t] = lines[next];
    const auto n = detail::parse_integer(t[0]);
    if (!n || *n < 3) throw fail(at, "face needs a vertex count of at least 3");
    if (t.size() < static_cast<std::size_t>(*n) + 1) throw fail(at, "face lists fewer indices than its count");
    std::vector<std::uint32_t> corners;
    for (long long k = 1; k <= *n; ++k) {
      const auto index = detail::parse_integer(t[static_cast<std::size_t>(k)]);
      if (!index || *index >= *nv)
        throw fail(at, "face index '" + std::string(t[static_cast<std::size_t>(k)]) + "' is not a vertex (" +
                           std::to_string(*nv) + " vertices)");
      corners.push_back(static_cast<std::uint32_t>(*index));
    }
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) mesh.faces.push_back({corners[0], corners[k], corners[k + 1]});
  }
  return mesh;
}

TriangleMesh read_off(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  if (bytes.find('\0') != std::string::npos) throw FormatError(path.string() + ": not a text OFF file (binary data)");
  return parse_off(bytes, path.string());
}

}  // namespace topomorph::storage
