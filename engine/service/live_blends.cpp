// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: live in-betweens and in-between meshes for the query service (design in live_blends.h).
#include "engine/service/live_blends.h"

#include <algorithm>
#include <vector>

#include "core/common/errors.h"

namespace topomorph::engine {

Correspondence record_correspondence(const storage::PairRecord& record, std::uint32_t from) {
  using storage::schema::kNoPart;
  using storage::schema::kNoPiece;
  using storage::schema::MatchKind;
  const bool swapped = from != record.source;
  struct Gathered {
    std::uint32_t index = 0;
    std::vector<std::uint32_t> stored_source, stored_target;
    std::vector<std::uint16_t> source_pieces, target_pieces;  // per stored part of each side
    std::uint8_t kind = 0, origin = 0, split = 0;
  };
  std::vector<Gathered> matches;
  const auto add_unique = [](std::vector<std::uint32_t>& side, std::vector<std::uint16_t>& pieces, std::uint32_t part,
                             std::uint16_t piece) {
    if (part == kNoPart || std::find(side.begin(), side.end(), part) != side.end()) return;
    side.push_back(part);
    pieces.push_back(piece);
  };
  for (const auto& row : record.part_pairs) {
    if (matches.empty() || matches.back().index != row.match)
      matches.push_back({row.match, {}, {}, {}, {}, row.kind, row.origin, row.split});
    Gathered& m = matches.back();
    add_unique(m.stored_source, m.source_pieces, row.source_part, row.piece);
    add_unique(m.stored_target, m.target_pieces, row.target_part, row.piece);
  }
  Correspondence c;
  for (const Gathered& g : matches) {
    if (g.stored_source.empty() || g.stored_target.empty()) continue;  // to nothing: the part is unmatched
    PartMatch m;
    const auto& from_side = swapped ? g.stored_target : g.stored_source;
    const auto& to_side = swapped ? g.stored_source : g.stored_target;
    for (std::uint32_t p : from_side) m.source.emplace_back(p);
    for (std::uint32_t p : to_side) m.target.emplace_back(p);
    m.origin = static_cast<MatchOrigin>(g.origin);
    m.split = static_cast<SplitForm>(g.split);
    if (m.split == SplitForm::Cut) {
      // The stored many side: the targets of a split, the sources of a merge.
      const bool many_stored_target = static_cast<MatchKind>(g.kind) != MatchKind::Merge;
      const auto& pieces = many_stored_target ? g.target_pieces : g.source_pieces;
      if (std::none_of(pieces.begin(), pieces.end(), [](std::uint16_t p) { return p == kNoPiece; }))
        m.pieces.assign(pieces.begin(), pieces.end());
    }
    c.matches.push_back(std::move(m));
  }
  return c;
}

LivePair prepare_live_pair(const StructureGraph& source, const StructureGraph& target, const Correspondence& correspondence) {
  LivePair p;
  p.plan = prepare_blend(source, target, correspondence);
  p.order = default_blend_order(*p.plan);
  return p;
}

MeshPair prepare_mesh_pair(const StructureGraph& source, const StructureGraph& target, const Correspondence& correspondence) {
  std::shared_ptr<const BlendPlan> plan = prepare_blend(source, target, correspondence);
  BlendOrder order = default_blend_order(*plan);
  const std::vector<BlendNodeId> nodes = blended_nodes(*plan);
  BlendSurfaces surfaces = prepare_blend_surfaces(*plan, nodes);
  return MeshPair{std::move(plan), std::move(order), std::move(surfaces)};
}

bool same_skeletons(const StructureGraph& a, const StructureGraph& b, double tolerance) {
  if (a.part_count() != b.part_count()) return false;
  for (std::size_t i = 0; i < a.part_count(); ++i) {
    const Part& p = a.parts[PartId(i)];
    const Part& q = b.parts[PartId(i)];
    if (p.name != q.name || p.is_curve() != q.is_curve() || p.control_count() != q.control_count()) return false;
    for (std::size_t k = 0; k < p.control_count(); ++k)
      if ((p.controls()[k] - q.controls()[k]).norm() > tolerance) return false;
  }
  return true;
}

TriangleMesh mesh_of_inbetween(const MeshPair& pair, const InBetween& inbetween) {
  std::vector<TriangleMesh> meshes;
  for (InBetweenPartResult& r : mesh_inbetween(*pair.plan, pair.surfaces, inbetween)) meshes.push_back(std::move(r.mesh));
  return merge_meshes(meshes);
}

}  // namespace topomorph::engine
