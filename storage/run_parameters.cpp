// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: run parameters as canonical lines.
#include "storage/run_parameters.h"

#include <fmt/format.h>

#include <map>

namespace topomorph::storage {
namespace {

/// "key=value" → (key, value); a line without '=' is all key.
std::pair<std::string, std::string> split_parameter(const std::string& line) {
  const std::size_t eq = line.find('=');
  if (eq == std::string::npos) return {line, ""};
  return {line.substr(0, eq), line.substr(eq + 1)};
}

}  // namespace

std::vector<std::string> parameter_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    lines.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return lines;
}

std::string parameter_text(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

std::string parameter_mismatch(const std::string& where, const std::string& stored, const std::string& wanted) {
  if (stored == wanted) return {};
  if (stored.empty()) return fmt::format("{} records no parameters but this run has some", where);
  if (wanted.empty()) return fmt::format("{} records its parameters but this run gives none", where);
  std::map<std::string, std::string> a, b;
  for (const std::string& line : parameter_lines(stored)) a.insert(split_parameter(line));
  for (const std::string& line : parameter_lines(wanted)) b.insert(split_parameter(line));
  auto ia = a.begin();
  auto ib = b.begin();
  while (ia != a.end() || ib != b.end()) {
    if (ib == b.end() || (ia != a.end() && ia->first < ib->first))
      return fmt::format("{} was made with {}={}, this run does not have {}", where, ia->first, ia->second, ia->first);
    if (ia == a.end() || ib->first < ia->first)
      return fmt::format("{} was made without {}, this run has {}={}", where, ib->first, ib->first, ib->second);
    if (ia->second != ib->second)
      return fmt::format("{} was made with {}={}, this run has {}", where, ia->first, ia->second, ib->second);
    ++ia;
    ++ib;
  }
  // Same keys and values, different bytes (order or duplicate lines): still not the same record.
  return fmt::format("{} records its parameters in another form than this run", where);
}

}  // namespace topomorph::storage
