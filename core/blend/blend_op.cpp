// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: per-part blend operations.
#include "core/blend/blend_op.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <tuple>

#include "core/blend/geometry_util.h"

namespace topomorph {
namespace {

enum class KindClass { MorphLike, Grow, Shrink };

KindClass class_of(NodeRole r) {
  if (r == NodeRole::Grow) return KindClass::Grow;
  if (r == NodeRole::Shrink) return KindClass::Shrink;
  return KindClass::MorphLike;
}

}  // namespace

const char* to_string(BlendOpKind kind) {
  switch (kind) {
    case BlendOpKind::Morph:
      return "morph";
    case BlendOpKind::Split:
      return "split";
    case BlendOpKind::Merge:
      return "merge";
    case BlendOpKind::Grow:
      return "grow";
    case BlendOpKind::Shrink:
      return "shrink";
  }
  return "unknown";
}

IdVector<BlendOpId, BlendOp> build_blend_ops(const AugmentedGraph& graph, const StructureGraph& source,
                                             const StructureGraph& target) {
  const std::size_t n = graph.nodes.size();
  std::vector<std::size_t> root(n);
  std::iota(root.begin(), root.end(), std::size_t{0});
  const auto find = [&root](std::size_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  const auto unite = [&](BlendNodeId a, BlendNodeId b) {
    if (class_of(graph.nodes[a].role) != class_of(graph.nodes[b].role)) return;
    const std::size_t ra = find(a.index()), rb = find(b.index());
    if (ra != rb) root[std::max(ra, rb)] = std::min(ra, rb);
  };
  for (const BlendFamily& f : graph.families)
    for (BlendNodeId p : f.pieces) unite(f.whole, p);
  // Nodes of one class sharing a symmetry group of either input (each class keeps its own first
  // member per group, so classes never merge).
  std::map<std::tuple<bool, GroupId, int>, BlendNodeId> class_first;
  for (BlendNodeId id : graph.nodes.ids()) {
    const AugmentedNode& node = graph.nodes[id];
    const int cls = static_cast<int>(class_of(node.role));
    if (node.source_part.is_valid() && node.role != NodeRole::SplitPiece)
      if (const auto g = source.group_of(node.source_part)) {
        const auto [it, inserted] = class_first.emplace(std::make_tuple(true, *g, cls), id);
        if (!inserted) unite(it->second, id);
      }
    if (node.target_part.is_valid() && node.role != NodeRole::MergePiece)
      if (const auto g = target.group_of(node.target_part)) {
        const auto [it, inserted] = class_first.emplace(std::make_tuple(false, *g, cls), id);
        if (!inserted) unite(it->second, id);
      }
  }

  std::vector<std::size_t> degree(n, 0);
  for (const AugmentedEdge& e : graph.edges) {
    ++degree[e.a.index()];
    ++degree[e.b.index()];
  }
  IdVector<BlendOpId, BlendOp> ops;
  std::vector<int> op_of_root(n, -1);
  for (BlendNodeId id : graph.nodes.ids()) {
    const std::size_t r = find(id.index());
    if (op_of_root[r] < 0) {
      op_of_root[r] = static_cast<int>(ops.size());
      ops.push_back({});
    }
    BlendOp& op = ops[BlendOpId(static_cast<std::size_t>(op_of_root[r]))];
    op.nodes.push_back(id);
    const AugmentedNode& node = graph.nodes[id];
    if ((node.before && !detail::is_curve(*node.before)) || (node.after && !detail::is_curve(*node.after))) op.has_sheet = true;
    op.valence = std::max(op.valence, degree[id.index()]);
  }
  for (BlendOp& op : ops) {
    bool split = false, merge = false;
    KindClass cls = class_of(graph.nodes[op.nodes.front()].role);
    for (BlendNodeId id : op.nodes) {
      const NodeRole r = graph.nodes[id].role;
      split = split || r == NodeRole::SplitPiece || r == NodeRole::SplitSource;
      merge = merge || r == NodeRole::MergePiece || r == NodeRole::MergeTarget;
    }
    if (cls == KindClass::Grow)
      op.kind = BlendOpKind::Grow;
    else if (cls == KindClass::Shrink)
      op.kind = BlendOpKind::Shrink;
    else if (split && !merge)
      op.kind = BlendOpKind::Split;
    else if (merge && !split)
      op.kind = BlendOpKind::Merge;
    else
      op.kind = BlendOpKind::Morph;
  }
  return ops;
}

}  // namespace topomorph
