// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: recursive blending.
#include "core/blend/recursive_blend.h"

#include <algorithm>
#include <map>

namespace topomorph {
namespace {

Correspondence from_pairs(const std::vector<std::pair<PartId, PartId>>& pairs) {
  std::map<PartId, std::vector<PartId>> by_source;
  for (const auto& [a, c] : pairs) by_source[a].push_back(c);
  Correspondence out;
  for (auto& [a, cs] : by_source) {
    std::sort(cs.begin(), cs.end());
    cs.erase(std::unique(cs.begin(), cs.end()), cs.end());
    PartMatch m;
    m.source = {a};
    m.target = std::move(cs);
    m.origin = MatchOrigin::Given;
    if (m.target.size() > 1) m.split = SplitForm::Clone;
    out.matches.push_back(std::move(m));
  }
  return join_shared_parts(out);
}

// Input parts of one side a node stands for.
std::vector<PartId> parts_of(const AugmentedGraph& g, BlendNodeId id, bool source_side) {
  const AugmentedNode& n = g.nodes[id];
  std::vector<PartId> out;
  const NodeRole whole = source_side ? NodeRole::MergeTarget : NodeRole::SplitSource;
  if (n.role == whole) {
    for (BlendNodeId p : g.families[n.family].pieces) {
      const PartId x = source_side ? g.nodes[p].source_part : g.nodes[p].target_part;
      if (std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);
    }
    return out;
  }
  const PartId x = source_side ? n.source_part : n.target_part;
  if (x.is_valid()) out.push_back(x);
  return out;
}

Correspondence to_side(const BlendPlan& plan, const InBetween& ib, bool source_side) {
  std::vector<std::pair<PartId, PartId>> pairs;
  for (std::size_t i = 0; i < ib.nodes.size(); ++i)
    for (PartId x : parts_of(plan.graph(), ib.nodes[i], source_side)) pairs.emplace_back(PartId(i), x);
  return from_pairs(pairs);
}

}  // namespace

Correspondence correspondence_to_source(const BlendPlan& plan, const InBetween& inbetween) {
  return to_side(plan, inbetween, true);
}

Correspondence correspondence_to_target(const BlendPlan& plan, const InBetween& inbetween) {
  return to_side(plan, inbetween, false);
}

Correspondence compose(const Correspondence& a_to_b, const Correspondence& b_to_c) {
  std::multimap<PartId, PartId> c_of_b;
  for (const auto& [b, c] : b_to_c.pairs()) c_of_b.emplace(b, c);
  std::vector<std::pair<PartId, PartId>> pairs;
  for (const auto& [a, b] : a_to_b.pairs()) {
    const auto [lo, hi] = c_of_b.equal_range(b);
    for (auto it = lo; it != hi; ++it) pairs.emplace_back(a, it->second);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return from_pairs(pairs);
}

Correspondence reversed(const Correspondence& c) {
  Correspondence out;
  for (const PartMatch& m : c.matches) {
    PartMatch r;
    r.source = m.target;
    r.target = m.source;
    r.origin = m.origin;
    if (r.target.size() > 1 && r.source.size() == 1) r.split = SplitForm::Clone;
    out.matches.push_back(std::move(r));
  }
  return out;
}

}  // namespace topomorph
