// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: per-part blend operations (thesis §4.4.5 "blending tasks"; STYLE §12: a BlendOp, never a
// "task") and the orders they run in.
#pragma once

#include <cstdint>
#include <vector>

#include "core/blend/augmented_graph.h"

namespace topomorph {

enum class BlendOpKind : std::uint8_t {
  Morph,   ///< 1 → 1 parts morph (the default flavour of a group mixing splits and merges)
  Split,   ///< a split source becomes its pieces, which morph to their target parts
  Merge,   ///< merge pieces morph into their target part, which then replaces them
  Grow,    ///< null nodes in Ĝ grow from their seeds
  Shrink,  ///< null nodes in Ĝ′ shrink to their seeds
};

[[nodiscard]] const char* to_string(BlendOpKind kind);

/// One operation: nodes that move together from their source state to their target state, with one
/// local time. Symmetric parts run together: nodes of one kind class (morph-like, grow, shrink) that
/// share a symmetry group on either input, or a split / merge family, form one op.
struct BlendOp {
  BlendOpKind kind = BlendOpKind::Morph;
  std::vector<BlendNodeId> nodes;  ///< ascending
  bool has_sheet = false;          ///< a member is a sheet on either side
  std::size_t valence = 0;         ///< most edges of a member (both sides)
};

/// One op must run entirely before another starts (a seed must exist while its null node moves).
struct OpDependency {
  BlendOpId first;
  BlendOpId then;
  bool operator==(const OpDependency&) const = default;
};

/// A sampled ordering (thesis §4.4.5 "Stochastic sampling"): slots of ops that start together, run
/// one after another over equal shares of the global time t ∈ [0, 1] (slot k of K over
/// [k/K, (k+1)/K]). Ops in no slot stay in their source state (part blending).
struct BlendOrder {
  std::vector<std::vector<BlendOpId>> slots;
  bool operator==(const BlendOrder&) const = default;
};

/// Groups the nodes of `graph` into ops (see BlendOp), in order of their smallest node.
[[nodiscard]] IdVector<BlendOpId, BlendOp> build_blend_ops(const AugmentedGraph& graph, const StructureGraph& source,
                                                           const StructureGraph& target);

}  // namespace topomorph
