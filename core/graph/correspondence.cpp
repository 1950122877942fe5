// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a part correspondence between two structural graphs.
#include "core/graph/correspondence.h"

#include <algorithm>

#include "core/graph/structure_graph.h"

namespace topomorph {
namespace {

std::vector<PartId> unnamed(const Correspondence& c, std::size_t part_count, bool source_side) {
  std::vector<bool> named(part_count, false);
  for (const PartMatch& m : c.matches)
    for (PartId p : source_side ? m.source : m.target)
      if (p.index() < part_count) named[p.index()] = true;
  std::vector<PartId> out;
  for (std::size_t i = 0; i < part_count; ++i)
    if (!named[i]) out.emplace_back(i);
  return out;
}

}  // namespace

std::vector<std::pair<PartId, PartId>> Correspondence::pairs() const {
  std::vector<std::pair<PartId, PartId>> out;
  for (const PartMatch& m : matches)
    for (PartId s : m.source)
      for (PartId t : m.target) out.emplace_back(s, t);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Correspondence resolve_names(const std::vector<NamedPartMatch>& named, const StructureGraph& source,
                             const StructureGraph& target) {
  Correspondence c;
  for (const NamedPartMatch& m : named) {
    PartMatch pm;
    for (const auto& s : m.source) pm.source.push_back(source.part_id(s));
    for (const auto& t : m.target) pm.target.push_back(target.part_id(t));
    c.matches.push_back(std::move(pm));
  }
  return c;
}

std::vector<PartId> unmatched_source(const Correspondence& c, const StructureGraph& source) {
  return unnamed(c, source.part_count(), true);
}

std::vector<PartId> unmatched_target(const Correspondence& c, const StructureGraph& target) {
  return unnamed(c, target.part_count(), false);
}

}  // namespace topomorph
