// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a part correspondence between two structural graphs.
#include "core/graph/correspondence.h"

#include <algorithm>
#include <numeric>
#include <tuple>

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

Correspondence join_shared_parts(const Correspondence& c) {
  // Union-find over matches: two matches join when they name a common source or target part.
  const std::size_t n = c.matches.size();
  std::vector<std::size_t> root(n);
  std::iota(root.begin(), root.end(), std::size_t{0});
  const auto find = [&root](std::size_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  std::vector<std::pair<std::pair<bool, PartId>, std::size_t>> owner;  // ((side, part), match)
  for (std::size_t m = 0; m < n; ++m) {
    for (PartId p : c.matches[m].source) owner.push_back({{false, p}, m});
    for (PartId p : c.matches[m].target) owner.push_back({{true, p}, m});
  }
  std::sort(owner.begin(), owner.end());
  for (std::size_t k = 1; k < owner.size(); ++k)
    if (owner[k].first == owner[k - 1].first) root[find(owner[k].second)] = find(owner[k - 1].second);

  std::vector<std::vector<std::size_t>> members(n);
  for (std::size_t m = 0; m < n; ++m) members[find(m)].push_back(m);
  Correspondence out;
  for (const auto& group : members) {
    if (group.empty()) continue;
    if (group.size() == 1) {
      out.matches.push_back(c.matches[group.front()]);
      continue;
    }
    PartMatch joined;
    joined.origin = c.matches[group.front()].origin;
    for (std::size_t m : group) {
      const PartMatch& piece = c.matches[m];
      joined.source.insert(joined.source.end(), piece.source.begin(), piece.source.end());
      joined.target.insert(joined.target.end(), piece.target.begin(), piece.target.end());
      if (piece.origin == MatchOrigin::Search) joined.origin = MatchOrigin::Search;
    }
    for (auto* side : {&joined.source, &joined.target}) {
      std::sort(side->begin(), side->end());
      side->erase(std::unique(side->begin(), side->end()), side->end());
    }
    if (joined.source.size() == 1 && joined.target.size() > 1) joined.split = SplitForm::Clone;
    out.matches.push_back(std::move(joined));
  }
  std::sort(out.matches.begin(), out.matches.end(),
            [](const PartMatch& a, const PartMatch& b) { return std::tie(a.source, a.target) < std::tie(b.source, b.target); });
  return out;
}

Correspondence resolve_names(const std::vector<NamedPartMatch>& named, const StructureGraph& source,
                             const StructureGraph& target) {
  Correspondence c;
  for (const NamedPartMatch& m : named) {
    PartMatch pm;
    pm.origin = MatchOrigin::Given;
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
