// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: augmented graphs (thesis §4.4.4).
#include "core/blend/augmented_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "core/blend/geometry_util.h"
#include "core/common/errors.h"

namespace topomorph {
namespace {

// An augmented edge side is added only where the two parts come within this fraction of ℓ (the
// part-connection threshold of thesis §4.4.6).
constexpr double kAugmentationGap = 0.05;

// One match as blended: 1 → 1, 1 → m (clone or cut) or k → 1.
struct ResolvedMatch {
  std::vector<PartId> source;
  std::vector<PartId> target;
  SplitForm split = SplitForm::None;
  std::vector<std::uint16_t> pieces;
};

// Many-to-many → 1-1 pairs by ascending centre distance, then the leftovers of the larger side
// attach to their nearest part of the other side (ALGORITHM-NOTES: resolve like deform-to-fit).
std::vector<ResolvedMatch> decompose(const PartMatch& m, const StructureGraph& source, const StructureGraph& target) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> d;
  for (std::size_t i = 0; i < m.source.size(); ++i)
    for (std::size_t j = 0; j < m.target.size(); ++j)
      d.emplace_back((source.parts[m.source[i]].centre() - target.parts[m.target[j]].centre()).squaredNorm(), i, j);
  std::sort(d.begin(), d.end());
  std::vector<int> partner_of_source(m.source.size(), -1), partner_of_target(m.target.size(), -1);
  for (const auto& [dist, i, j] : d) {
    if (partner_of_source[i] >= 0 || partner_of_target[j] >= 0) continue;
    partner_of_source[i] = static_cast<int>(j);
    partner_of_target[j] = static_cast<int>(i);
  }
  // groups[i]: the targets source i maps to (split when > 1); merged[j]: sources of target j.
  std::vector<std::vector<std::size_t>> targets_of(m.source.size()), sources_of(m.target.size());
  for (std::size_t i = 0; i < m.source.size(); ++i)
    if (partner_of_source[i] >= 0) targets_of[i].push_back(static_cast<std::size_t>(partner_of_source[i]));
  for (const auto& [dist, i, j] : d) {
    if (partner_of_target[j] < 0) {  // leftover target: nearest source (first in ascending order)
      partner_of_target[j] = static_cast<int>(i);
      targets_of[i].push_back(j);
    }
  }
  for (std::size_t i = 0; i < m.source.size(); ++i) {
    if (!targets_of[i].empty()) continue;
    for (const auto& [dist, i2, j] : d) {  // leftover source: nearest target
      if (i2 != i) continue;
      sources_of[j].push_back(i);
      break;
    }
  }
  std::vector<ResolvedMatch> out;
  for (std::size_t i = 0; i < m.source.size(); ++i) {
    if (targets_of[i].empty()) continue;
    std::sort(targets_of[i].begin(), targets_of[i].end());
    const std::size_t j0 = targets_of[i].front();
    if (targets_of[i].size() == 1 && !sources_of[j0].empty()) continue;  // becomes a merge below
    ResolvedMatch r;
    r.source = {m.source[i]};
    for (std::size_t j : targets_of[i]) r.target.push_back(m.target[j]);
    if (r.target.size() > 1) r.split = SplitForm::Clone;
    out.push_back(std::move(r));
  }
  for (std::size_t j = 0; j < m.target.size(); ++j) {
    if (sources_of[j].empty()) continue;
    ResolvedMatch r;
    r.source = {m.source[static_cast<std::size_t>(partner_of_target[j])]};
    for (std::size_t i : sources_of[j]) r.source.push_back(m.source[i]);
    std::sort(r.source.begin(), r.source.end());
    r.target = {m.target[j]};
    out.push_back(std::move(r));
  }
  return out;
}

bool valid_cut(const ResolvedMatch& r, const StructureGraph& source, const StructureGraph& target) {
  if (r.split != SplitForm::Cut || r.source.size() != 1 || r.pieces.size() != r.target.size()) return false;
  if (!source.parts[r.source[0]].is_curve()) return false;
  std::vector<bool> seen(r.target.size(), false);
  for (std::size_t k = 0; k < r.target.size(); ++k) {
    if (!target.parts[r.target[k]].is_curve() || r.pieces[k] >= r.target.size() || seen[r.pieces[k]]) return false;
    seen[r.pieces[k]] = true;
  }
  return true;
}

// Which nodes carry one input contact (thesis §4.4.4; the code copies a split part's links to every
// clone). Here a split source's contact goes to the whole and to the clones whose target parts touch
// the other end's counterpart in the target (a cut: the piece whose range holds the coordinate);
// when no clone qualifies, to the clone whose target part lies nearest the contact point. Merge
// pieces receive the merge target's target contacts by the same rule on the source side.
class ContactCarriers {
 public:
  ContactCarriers(const AugmentedGraph& g, const StructureGraph& source, const StructureGraph& target) : g_(g) {
    for (int side = 0; side < 2; ++side) {
      const StructureGraph& graph = side == 0 ? source : target;
      auto& adj = adjacency_[side];
      adj.assign(graph.part_count(), std::vector<bool>(graph.part_count(), false));
      for (const Contact& c : graph.contacts) {
        adj[c.a.index()][c.b.index()] = true;
        adj[c.b.index()][c.a.index()] = true;
      }
      auto& centres = centres_[side];
      for (const Part& part : graph.parts) centres.push_back(part.centre());
    }
  }

  // Node pairs carrying a contact of `graph` (the side's input) between parts p and q.
  std::vector<std::pair<BlendNodeId, BlendNodeId>> carriers(bool source_side, const StructureGraph& graph,
                                                            const Contact& c) const {
    const BlendNodeId x = whole(source_side, c.a), y = whole(source_side, c.b);
    const std::vector<BlendNodeId> px = pieces(source_side, x), py = pieces(source_side, y);
    std::vector<std::pair<BlendNodeId, BlendNodeId>> out{{x, y}};
    const auto cut_holds = [&](BlendNodeId piece, PartCoord at) {
      const CoordMap& m = g_.nodes[piece].pair->source_map;
      const bool last = m.u1 >= 1.0;
      return at.u >= m.u0 && (last ? at.u <= m.u1 : at.u < m.u1);
    };
    const auto is_cut = [&](BlendNodeId whole_node) {
      const AugmentedNode& n = g_.nodes[whole_node];
      return n.family != kNoFamily && g_.families[n.family].form == SplitForm::Cut;
    };
    std::vector<BlendNodeId> ax{x}, by{y};
    ax.insert(ax.end(), px.begin(), px.end());
    by.insert(by.end(), py.begin(), py.end());
    bool x_pieces_used = false, y_pieces_used = false;
    for (BlendNodeId a : ax)
      for (BlendNodeId b : by) {
        if (a == x && b == y) continue;
        const bool a_piece = a != x, b_piece = b != y;
        if (a_piece && is_cut(x) && !cut_holds(a, c.middle_a())) continue;
        if (b_piece && is_cut(y) && !cut_holds(b, c.middle_b())) continue;
        const bool geometric = (!a_piece || is_cut(x)) && (!b_piece || is_cut(y));
        if (!geometric && !touch(!source_side, counterparts(source_side, a), counterparts(source_side, b))) continue;
        out.emplace_back(a, b);
        x_pieces_used = x_pieces_used || a_piece;
        y_pieces_used = y_pieces_used || b_piece;
      }
    const Vec3 at_a = graph.parts[c.a].point(c.middle_a().u, c.middle_a().v);
    const Vec3 at_b = graph.parts[c.b].point(c.middle_b().u, c.middle_b().v);
    if (!px.empty() && !x_pieces_used)
      out.emplace_back(nearest(source_side, px, at_a), py.empty() ? y : nearest(source_side, py, at_b));
    if (!py.empty() && !y_pieces_used)
      out.emplace_back(px.empty() ? x : nearest(source_side, px, at_a), nearest(source_side, py, at_b));
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

 private:
  BlendNodeId whole(bool source_side, PartId p) const {
    if (source_side) return g_.node_of_source_part[p];
    for (BlendNodeId n : g_.nodes_of_target_part[p])
      if (g_.nodes[n].role != NodeRole::MergePiece) return n;
    return g_.nodes_of_target_part[p].front();
  }
  std::vector<BlendNodeId> pieces(bool source_side, BlendNodeId whole_node) const {
    const AugmentedNode& n = g_.nodes[whole_node];
    const NodeRole role = source_side ? NodeRole::SplitSource : NodeRole::MergeTarget;
    if (n.role != role) return {};
    return g_.families[n.family].pieces;
  }
  // Parts of the other input a node stands for.
  std::vector<PartId> counterparts(bool source_side, BlendNodeId n) const {
    const AugmentedNode& node = g_.nodes[n];
    std::vector<PartId> out;
    const NodeRole whole_role = source_side ? NodeRole::SplitSource : NodeRole::MergeTarget;
    if (node.role == whole_role) {
      for (BlendNodeId p : g_.families[node.family].pieces)
        out.push_back(source_side ? g_.nodes[p].target_part : g_.nodes[p].source_part);
      return out;
    }
    const PartId other = source_side ? node.target_part : node.source_part;
    if (other.is_valid()) out.push_back(other);
    return out;
  }
  bool touch(bool source_graph, const std::vector<PartId>& a, const std::vector<PartId>& b) const {
    const auto& adj = adjacency_[source_graph ? 0 : 1];
    for (PartId x : a)
      for (PartId y : b)
        if (adj[x.index()][y.index()]) return true;
    return false;
  }
  // The piece whose counterpart on the other input lies nearest the contact point.
  BlendNodeId nearest(bool source_side, const std::vector<BlendNodeId>& list, const Vec3& at) const {
    BlendNodeId best = list.front();
    double best_d = std::numeric_limits<double>::infinity();
    for (BlendNodeId p : list) {
      const PartId other = source_side ? g_.nodes[p].target_part : g_.nodes[p].source_part;
      const double d = (centres_[source_side ? 1 : 0][other.index()] - at).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = p;
      }
    }
    return best;
  }

  const AugmentedGraph& g_;
  std::vector<std::vector<bool>> adjacency_[2];
  std::vector<Vec3> centres_[2];
};

// A node's geometry on one side, for coordinates in its common parametrisation (the pair when it has
// one, else its pure-state geometry).
const PartGeometry& side_geometry(const AugmentedNode& n, bool source_side) {
  if (n.pair) return source_side ? n.pair->source : n.pair->target;
  return source_side ? *n.before : *n.after;
}

const CoordMap* side_map(const AugmentedNode& n, bool source_side) {
  if (!n.pair) return nullptr;
  return source_side ? &n.pair->source_map : &n.pair->target_map;
}

PartCoord to_common(const AugmentedNode& n, bool source_side, PartCoord c, bool input_is_curve) {
  const CoordMap* m = side_map(n, source_side);
  return m ? m->to_common(c, input_is_curve) : c;
}

PartCoord to_input(const AugmentedNode& n, bool source_side, PartCoord c, bool input_is_curve) {
  const CoordMap* m = side_map(n, source_side);
  return m ? m->to_input(c, input_is_curve) : c;
}

}  // namespace

const char* to_string(NodeRole role) {
  switch (role) {
    case NodeRole::Morph:
      return "morph";
    case NodeRole::SplitPiece:
      return "split-piece";
    case NodeRole::SplitSource:
      return "split-source";
    case NodeRole::MergePiece:
      return "merge-piece";
    case NodeRole::MergeTarget:
      return "merge-target";
    case NodeRole::Grow:
      return "grow";
    case NodeRole::Shrink:
      return "shrink";
  }
  return "unknown";
}

std::vector<BlendEdgeId> AugmentedGraph::edges_of(BlendNodeId n) const {
  std::vector<BlendEdgeId> out;
  for (BlendEdgeId e : edges.ids())
    if (edges[e].a == n || edges[e].b == n) out.push_back(e);
  return out;
}

void check_correspondence(const StructureGraph& source, const StructureGraph& target, const Correspondence& c) {
  for (std::size_t m = 0; m < c.matches.size(); ++m) {
    const PartMatch& pm = c.matches[m];
    if (pm.source.empty() || pm.target.empty())
      throw InvalidInput("correspondence match " + std::to_string(m) + " has an empty " +
                         (pm.source.empty() ? "source" : "target") + " side");
    for (PartId p : pm.source)
      if (!source.parts.contains(p))
        throw NotFound("correspondence match " + std::to_string(m) + " names source part " + std::to_string(p.value) + ", but '" +
                       source.name + "' has " + std::to_string(source.part_count()) + " parts");
    for (PartId p : pm.target)
      if (!target.parts.contains(p))
        throw NotFound("correspondence match " + std::to_string(m) + " names target part " + std::to_string(p.value) + ", but '" +
                       target.name + "' has " + std::to_string(target.part_count()) + " parts");
  }
}

AugmentedGraph build_augmented_graph(const StructureGraph& source, const StructureGraph& target,
                                     const Correspondence& correspondence) {
  check_correspondence(source, target, correspondence);
  const Correspondence joined = join_shared_parts(correspondence);
  std::vector<ResolvedMatch> matches;
  for (const PartMatch& m : joined.matches) {
    if (m.source.size() > 1 && m.target.size() > 1) {
      for (ResolvedMatch& r : decompose(m, source, target)) matches.push_back(std::move(r));
    } else {
      matches.push_back({m.source, m.target,
                         m.target.size() > 1 ? (m.split == SplitForm::None ? SplitForm::Clone : m.split) : SplitForm::None,
                         m.pieces});
    }
  }
  AugmentedGraph g;
  for (const ResolvedMatch& r : matches) {
    PartMatch pm;
    pm.source = r.source;
    pm.target = r.target;
    pm.split = r.split;
    pm.pieces = r.pieces;
    g.resolved.matches.push_back(std::move(pm));
  }
  std::vector<int> match_of_source(source.part_count(), -1), match_of_target(target.part_count(), -1);
  for (std::size_t i = 0; i < matches.size(); ++i) {
    for (PartId p : matches[i].source) match_of_source[p.index()] = static_cast<int>(i);
    for (PartId p : matches[i].target) match_of_target[p.index()] = static_cast<int>(i);
  }
  g.node_of_source_part.resize(source.part_count());
  g.nodes_of_target_part.resize(target.part_count());
  std::set<std::string> taken;
  const auto add = [&](AugmentedNode n) {
    const BlendNodeId id = g.nodes.push_back(std::move(n));
    taken.insert(g.nodes[id].name);
    return id;
  };
  const auto target_name = [&](const std::string& base) {
    if (!taken.count(base)) return base;
    for (int k = 1;; ++k) {
      const std::string name = base + (k == 1 ? " (target)" : " (target " + std::to_string(k) + ")");
      if (!taken.count(name)) return name;
    }
  };

  // Source-named nodes in source part order.
  std::vector<BlendNodeId> split_source_node(matches.size()), merge_target_node(matches.size());
  for (PartId p : source.parts.ids()) {
    const Part& part = source.parts[p];
    AugmentedNode n;
    n.name = part.name;
    n.source_part = p;
    n.before = part.geometry;
    const int mi = match_of_source[p.index()];
    if (mi < 0) {
      n.role = NodeRole::Shrink;
    } else {
      const ResolvedMatch& r = matches[static_cast<std::size_t>(mi)];
      if (r.source.size() == 1 && r.target.size() == 1) {
        n.role = NodeRole::Morph;
        n.target_part = r.target[0];
        n.after = target.parts[r.target[0]].geometry;
        n.pair = align_parts(part, target.parts[r.target[0]]);
      } else if (r.source.size() == 1) {
        n.role = NodeRole::SplitSource;
      } else {
        n.role = NodeRole::MergePiece;
        n.target_part = r.target[0];
        n.pair = align_parts(part, target.parts[r.target[0]]);
      }
    }
    const BlendNodeId id = add(std::move(n));
    g.node_of_source_part[p] = id;
    if (mi >= 0 && g.nodes[id].role == NodeRole::SplitSource) split_source_node[static_cast<std::size_t>(mi)] = id;
  }
  // Families in match order: split pieces (target order), merge targets.
  for (std::size_t mi = 0; mi < matches.size(); ++mi) {
    const ResolvedMatch& r = matches[mi];
    if (r.source.size() == 1 && r.target.size() > 1) {
      BlendFamily f;
      f.is_split = true;
      f.form = valid_cut(r, source, target) ? SplitForm::Cut : SplitForm::Clone;
      f.whole = split_source_node[mi];
      const auto family = static_cast<std::uint32_t>(g.families.size());
      g.nodes[f.whole].family = family;
      const Part& sp = source.parts[r.source[0]];
      for (std::size_t k = 0; k < r.target.size(); ++k) {
        const Part& tp = target.parts[r.target[k]];
        AugmentedNode n;
        n.name = target_name(tp.name);
        n.role = NodeRole::SplitPiece;
        n.source_part = r.source[0];
        n.target_part = r.target[k];
        n.family = family;
        n.split = f.form;
        n.after = tp.geometry;
        if (f.form == SplitForm::Cut) {
          n.piece = r.pieces[k];
          n.pair = align_parts(sp, tp, CurvePiece{r.pieces[k], r.target.size()});
        } else {
          n.pair = align_parts(sp, tp);
        }
        f.pieces.push_back(add(std::move(n)));
      }
      g.families.push_back(std::move(f));
    } else if (r.source.size() > 1) {
      BlendFamily f;
      f.is_split = false;
      const auto family = static_cast<std::uint32_t>(g.families.size());
      for (PartId s : r.source) {
        const BlendNodeId piece = g.node_of_source_part[s];
        g.nodes[piece].family = family;
        f.pieces.push_back(piece);
      }
      const Part& tp = target.parts[r.target[0]];
      AugmentedNode n;
      n.name = target_name(tp.name);
      n.role = NodeRole::MergeTarget;
      n.target_part = r.target[0];
      n.family = family;
      n.after = tp.geometry;
      f.whole = add(std::move(n));
      merge_target_node[mi] = f.whole;
      g.families.push_back(std::move(f));
    }
  }
  for (PartId t : target.parts.ids()) {
    if (match_of_target[t.index()] >= 0) continue;
    AugmentedNode n;
    n.name = target_name(target.parts[t].name);
    n.role = NodeRole::Grow;
    n.target_part = t;
    n.after = target.parts[t].geometry;
    add(std::move(n));
  }
  for (BlendNodeId id : g.nodes.ids()) {
    const AugmentedNode& n = g.nodes[id];
    if (n.target_part.is_valid() && n.role != NodeRole::MergePiece) g.nodes_of_target_part[n.target_part].push_back(id);
  }
  for (const BlendFamily& f : g.families)
    if (!f.is_split)
      for (BlendNodeId p : f.pieces) g.nodes_of_target_part[g.nodes[p].target_part].push_back(p);

  // Edges from input contacts, side by side; a node pair connected on both sides becomes one edge.
  std::map<std::pair<BlendNodeId, BlendNodeId>, std::vector<BlendEdgeId>> by_pair;
  const auto add_side = [&](bool source_side, BlendNodeId a, BlendNodeId b, EdgeSide side) {
    if (b < a) {
      std::swap(a, b);
      std::swap(side.on_a, side.on_b);
      std::swap(side.common_a, side.common_b);
      side.delta = -side.delta;
    }
    auto& list = by_pair[{a, b}];
    for (BlendEdgeId e : list) {
      EdgeSide& slot = source_side ? g.edges[e].source : g.edges[e].target;
      if (!slot.present) {
        slot = std::move(side);
        return;
      }
    }
    AugmentedEdge edge;
    edge.a = a;
    edge.b = b;
    (source_side ? edge.source : edge.target) = std::move(side);
    list.push_back(g.edges.push_back(std::move(edge)));
  };
  const ContactCarriers carriers(g, source, target);
  for (int pass = 0; pass < 2; ++pass) {
    const bool source_side = pass == 0;
    const StructureGraph& graph = source_side ? source : target;
    const auto add_contact = [&](const Contact& c, BlendNodeId na, BlendNodeId nb) {
      const AugmentedNode& A = g.nodes[na];
      const AugmentedNode& B = g.nodes[nb];
      EdgeSide side;
      side.present = true;
      side.is_input_contact = true;
      side.kind = c.kind;
      side.on_a = c.coords_a;
      side.on_b = c.coords_b;
      side.common_a = to_common(A, source_side, c.middle_a(), graph.parts[c.a].is_curve());
      side.common_b = to_common(B, source_side, c.middle_b(), graph.parts[c.b].is_curve());
      side.delta =
          graph.parts[c.b].point(c.middle_b().u, c.middle_b().v) - graph.parts[c.a].point(c.middle_a().u, c.middle_a().v);
      add_side(source_side, na, nb, std::move(side));
    };
    std::vector<bool> carried(g.nodes.size(), false);
    for (const Contact& c : graph.contacts)
      for (const auto& [na, nb] : carriers.carriers(source_side, graph, c)) {
        if (na == nb) continue;
        add_contact(c, na, nb);
        carried[na.index()] = carried[nb.index()] = true;
      }
    // A piece no contact of its whole went to (a clone on this side of nothing it touches in the
    // other input) still takes the whole's contact nearest its counterpart, so it stays attached.
    for (const BlendFamily& f : g.families) {
      if (f.is_split != source_side) continue;
      const PartId whole_part = source_side ? g.nodes[f.whole].source_part : g.nodes[f.whole].target_part;
      for (BlendNodeId piece : f.pieces) {
        if (carried[piece.index()]) continue;
        const AugmentedNode& pn = g.nodes[piece];
        const StructureGraph& other_graph = source_side ? target : source;
        const Vec3 there = other_graph.parts[source_side ? pn.target_part : pn.source_part].centre();
        const Contact* best = nullptr;
        double best_d = std::numeric_limits<double>::infinity();
        for (const Contact& c : graph.contacts) {
          if (!c.touches(whole_part)) continue;
          const bool on_a = c.a == whole_part;
          const PartCoord at = on_a ? c.middle_a() : c.middle_b();
          const double d = (graph.parts[whole_part].point(at.u, at.v) - there).squaredNorm();
          if (d < best_d) {
            best_d = d;
            best = &c;
          }
        }
        if (!best) continue;
        const bool on_a = best->a == whole_part;
        const PartId other_part = on_a ? best->b : best->a;
        const BlendNodeId other = source_side ? g.node_of_source_part[other_part] : [&] {
          for (BlendNodeId x : g.nodes_of_target_part[other_part])
            if (g.nodes[x].role != NodeRole::MergePiece) return x;
          return g.nodes_of_target_part[other_part].front();
        }();
        if (other == piece) continue;
        if (on_a)
          add_contact(*best, piece, other);
        else
          add_contact(*best, other, piece);
      }
    }
  }

  // Augmentation (thesis §4.4.4): Ĝ gets the edges of split pieces ({split, original}, {split,
  // split}); Ĝ′ the edges of merge pieces. Coordinates at the closest points on the lacking side.
  const auto has_side_geometry = [&](BlendNodeId n, bool source_side) {
    const AugmentedNode& node = g.nodes[n];
    return node.pair.has_value() && (source_side ? node.role != NodeRole::Grow : node.role != NodeRole::Shrink);
  };
  const double scale = 0.5 * (source.bounding_box().diagonal().norm() + target.bounding_box().diagonal().norm());
  // The kind of the input part a node holds on one side (how its input coordinates are read).
  const auto input_is_curve = [&](BlendNodeId n, bool source_side) {
    const AugmentedNode& node = g.nodes[n];
    return source_side ? source.parts[node.source_part].is_curve() : target.parts[node.target_part].is_curve();
  };
  for (BlendEdgeId e : g.edges.ids()) {
    AugmentedEdge& edge = g.edges[e];
    for (int pass = 0; pass < 2; ++pass) {
      const bool fill_source = pass == 0;
      EdgeSide& lacking = fill_source ? edge.source : edge.target;
      const EdgeSide& known = fill_source ? edge.target : edge.source;
      if (lacking.present || !known.present) continue;
      const NodeRole ra = g.nodes[edge.a].role, rb = g.nodes[edge.b].role;
      const NodeRole piece_role = fill_source ? NodeRole::SplitPiece : NodeRole::MergePiece;
      if (ra != piece_role && rb != piece_role) continue;
      if (!has_side_geometry(edge.a, fill_source) || !has_side_geometry(edge.b, fill_source)) continue;
      const AugmentedNode& A = g.nodes[edge.a];
      const AugmentedNode& B = g.nodes[edge.b];
      const PartGeometry& ga = side_geometry(A, fill_source);
      const PartGeometry& gb = side_geometry(B, fill_source);
      const bool siblings = A.family != kNoFamily && A.family == B.family;
      EdgeSide side;
      side.present = true;
      side.is_input_contact = false;
      if (siblings) {
        // Clones of one part coincide on the lacking side: keep the known side's coordinates.
        side.common_a = known.common_a;
        side.common_b = known.common_b;
      } else {
        std::tie(side.common_a, side.common_b) = detail::closest_coords(ga, gb);
      }
      side.on_a = {to_input(A, fill_source, side.common_a, input_is_curve(edge.a, fill_source))};
      side.on_b = {to_input(B, fill_source, side.common_b, input_is_curve(edge.b, fill_source))};
      side.delta = detail::point_at(gb, side.common_b) - detail::point_at(ga, side.common_a);
      // Only parts that (nearly) touch on that side are connected there: a fabricated contact across
      // a gap would pull them apart or together as soon as either moved.
      if (!siblings && side.delta.norm() > kAugmentationGap * scale) continue;
      lacking = std::move(side);
    }
    edge.life = edge.source.present && edge.target.present ? EdgeLife::Shared
                : edge.source.present                      ? EdgeLife::SourceOnly
                                                           : EdgeLife::TargetOnly;
  }

  // Crossings: a Morph node's SourceOnly edge to a Morph node paired with its TargetOnly edge to
  // another Morph node, closest coordinates on the owner first.
  std::vector<bool> used(g.edges.size(), false);
  for (BlendNodeId owner : g.nodes.ids()) {
    if (g.nodes[owner].role != NodeRole::Morph) continue;
    std::vector<std::tuple<double, BlendEdgeId, BlendEdgeId>> candidates;
    for (BlendEdgeId es : g.edges.ids()) {
      const AugmentedEdge& s = g.edges[es];
      if (s.life != EdgeLife::SourceOnly || (s.a != owner && s.b != owner) || used[es.index()]) continue;
      const BlendNodeId from = s.other(owner);
      if (g.nodes[from].role != NodeRole::Morph) continue;
      const PartCoord cs = s.a == owner ? s.source.common_a : s.source.common_b;
      for (BlendEdgeId et : g.edges.ids()) {
        const AugmentedEdge& t = g.edges[et];
        if (t.life != EdgeLife::TargetOnly || (t.a != owner && t.b != owner) || used[et.index()]) continue;
        const BlendNodeId to = t.other(owner);
        if (g.nodes[to].role != NodeRole::Morph || to == from) continue;
        const PartCoord ct = t.a == owner ? t.target.common_a : t.target.common_b;
        candidates.emplace_back(std::hypot(cs.u - ct.u, cs.v - ct.v), es, et);
      }
    }
    std::sort(candidates.begin(), candidates.end());
    for (const auto& [d, es, et] : candidates) {
      if (used[es.index()] || used[et.index()]) continue;
      used[es.index()] = used[et.index()] = true;
      g.crossings.push_back({owner, es, et});
    }
  }
  return g;
}

}  // namespace topomorph
