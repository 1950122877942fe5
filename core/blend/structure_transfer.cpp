// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: structure transfer — the GeoTopo deformation applied to the source's meshes.
#include "core/blend/structure_transfer.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <string>

#include "core/blend/reconstruct_part.h"
#include "core/common/errors.h"

namespace topomorph {
namespace {

std::vector<Vec3> samples_of(const PartGeometry& g) {
  if (const auto* c = std::get_if<BSplineCurve>(&g)) return c->sample(9);
  return std::get<BSplineSheet>(g).sample(9);
}

// Symmetric mean nearest-sample distance of two skeletons (metres).
double skeleton_distance(const PartGeometry& a, const PartGeometry& b) {
  const std::vector<Vec3> pa = samples_of(a), pb = samples_of(b);
  auto one_way = [](const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
    double sum = 0.0;
    for (const Vec3& p : from) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec3& q : to) best = std::min(best, (p - q).squaredNorm());
      sum += std::sqrt(best);
    }
    return sum / static_cast<double>(from.size());
  };
  return 0.5 * (one_way(pa, pb) + one_way(pb, pa));
}

// The part a deformed-graph part was copied from: itself, or for a split copy "<name>[k]" the
// part named <name>.
PartId origin_part(const StructureGraph& graph, const std::string& name) {
  if (const auto p = graph.find_part(name)) return *p;
  if (!name.empty() && name.back() == ']') {
    const auto open = name.rfind('[');
    if (open != std::string::npos && open + 2 < name.size() &&
        std::all_of(name.begin() + static_cast<std::ptrdiff_t>(open) + 1, name.end() - 1,
                    [](unsigned char c) { return std::isdigit(c) != 0; }))
      if (const auto p = graph.find_part(name.substr(0, open))) return *p;
  }
  throw InvalidInput("structure transfer: deformed part '" + name + "' of shape '" + graph.name + "' matches no part");
}

// Of `candidates` (parts of `graph`; all parts when empty), the one whose skeleton lies closest to g.
PartId closest_part(const StructureGraph& graph, const std::vector<PartId>& candidates, const PartGeometry& g) {
  const std::vector<PartId> all = candidates.empty() ? graph.parts.ids() : candidates;
  PartId best = all.front();
  double best_d = std::numeric_limits<double>::infinity();
  for (PartId p : all) {
    const double d = skeleton_distance(graph.parts[p].geometry, g);
    if (d < best_d - 1e-15) {
      best_d = d;
      best = p;
    }
  }
  return best;
}

std::vector<PartId> partners(const Correspondence& c, PartId part, bool of_source) {
  std::vector<PartId> out;
  for (const auto& [s, t] : c.pairs())
    if ((of_source ? s : t) == part) out.push_back(of_source ? t : s);
  return out;
}

Part carried(const Part& source_part, const PartGeometry& geometry, TriangleMesh mesh) {
  Part out = source_part;
  out.geometry = geometry;
  out.mesh = std::move(mesh);
  out.mesh_path.clear();
  out.surface_samples.clear();
  return out;
}

// The graph without the `dropped` parts (ascending), their contacts and group places; groups left
// with fewer than two members go too.
StructureGraph without_parts(const StructureGraph& g, const std::vector<PartId>& dropped) {
  if (dropped.empty()) return g;
  StructureGraph out;
  out.name = g.name;
  IdVector<PartId, PartId> remap(g.part_count());
  for (PartId p : g.parts.ids())
    if (!std::binary_search(dropped.begin(), dropped.end(), p)) remap[p] = out.parts.push_back(g.parts[p]);
  for (const Contact& c : g.contacts) {
    if (!remap[c.a].is_valid() || !remap[c.b].is_valid()) continue;
    Contact k = c;
    k.a = remap[c.a];
    k.b = remap[c.b];
    out.contacts.push_back(std::move(k));
  }
  for (const SymmetryGroup& group : g.groups) {
    SymmetryGroup k = group;
    k.members.clear();
    for (PartId m : group.members)
      if (remap[m].is_valid()) k.members.push_back(remap[m]);
    if (k.members.size() >= 2) out.groups.push_back(std::move(k));
  }
  return out;
}

}  // namespace

StructureTransferResult transfer_structure(const StructureGraph& source, const StructureGraph& target,
                                           const StructureTransferOptions& options) {
  for (const Part& p : source.parts)
    if (!p.mesh || p.mesh->empty() || p.mesh->faces.empty())
      throw InvalidInput("structure transfer: part '" + p.name + "' of shape '" + source.name + "' has no mesh");
  GeoTopoOptions geotopo = options.geotopo;
  geotopo.keep_deformed = true;
  StructureTransferResult result;
  result.correspondence = correspond(source, target, geotopo);
  StructureGraph deformed = std::move(result.correspondence.deformed);
  result.correspondence.deformed = StructureGraph{};
  const Correspondence& matches = result.correspondence.correspondence;

  if (!result.correspondence.reversed) {
    // The deformed graph is the source fitted onto the target: carry each part's mesh onto it.
    result.graph = std::move(deformed);
    for (PartId q : result.graph.parts.ids()) {
      Part& part = result.graph.parts[q];
      const PartId p = origin_part(source, part.name);
      const Part& from = source.parts[p];
      part.mesh = deform_part_mesh(*from.mesh, from.geometry, part.geometry, part.name, options.frames);
      part.mesh_path.clear();
      part.surface_samples.clear();
      const PartId t = closest_part(target, partners(matches, p, true), part.geometry);
      result.parts.push_back({q, p, t});
    }
    return result;
  }

  // Backward search won: `deformed` is the target fitted onto the source (in the source's frame).
  // Each fitted target copy lies on one source part; that part goes from the copy to the target
  // part the copy came from.
  struct Placement {
    PartId source;
    PartId target;
    PartId copy;  // in `deformed`
  };
  std::vector<Placement> placements;
  for (PartId q : deformed.parts.ids()) {
    const PartId t = origin_part(target, deformed.parts[q].name);
    const PartId s = closest_part(source, partners(matches, t, false), deformed.parts[q].geometry);
    placements.push_back({s, t, q});
  }
  std::stable_sort(placements.begin(), placements.end(),
                   [](const Placement& a, const Placement& b) { return a.source < b.source; });
  StructureGraph graph = source;
  std::vector<Part> copies;
  std::vector<TransferredPart> copy_records;
  std::vector<PartId> placed;
  for (std::size_t i = 0; i < placements.size();) {
    const PartId s = placements[i].source;
    const Part& from = source.parts[s];
    for (std::size_t k = 0; i < placements.size() && placements[i].source == s; ++i, ++k) {
      const PartGeometry& fitted = deformed.parts[placements[i].copy].geometry;
      const PartGeometry& onto = target.parts[placements[i].target].geometry;
      const std::string name = k == 0 ? from.name : from.name + "[" + std::to_string(k) + "]";
      TriangleMesh mesh = deform_part_mesh(*from.mesh, fitted, onto, name, options.frames);
      std::vector<Vec3> controls = deform_points(from.controls(), fitted, onto, name, options.frames);
      PartGeometry geometry = from.geometry;
      std::visit([&](auto& g) { g.controls() = std::move(controls); }, geometry);
      Part part = carried(from, geometry, std::move(mesh));
      if (k == 0) {
        graph.parts[s] = std::move(part);
        placed.push_back(s);
      } else {
        part.name = name;
        copies.push_back(std::move(part));
        copy_records.push_back({PartId{}, s, placements[i].target});
      }
    }
  }
  for (PartId s : source.parts.ids())
    if (!std::binary_search(placed.begin(), placed.end(), s)) result.dropped.push_back(s);
  // Split copies follow the source parts, in source part order, as in GeoTopoResult::deformed.
  graph = without_parts(graph, result.dropped);
  for (PartId q : graph.parts.ids()) {
    const PartId s = source.find_part(graph.parts[q].name).value();
    const auto it = std::find_if(placements.begin(), placements.end(), [&](const Placement& p) { return p.source == s; });
    result.parts.push_back({q, s, it->target});
  }
  for (std::size_t i = 0; i < copies.size(); ++i) {
    copy_records[i].part = graph.parts.push_back(std::move(copies[i]));
    result.parts.push_back(copy_records[i]);
  }
  result.graph = std::move(graph);
  return result;
}

}  // namespace topomorph
