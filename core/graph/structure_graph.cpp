// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the structural graph of a shape.
#include "core/graph/structure_graph.h"

#include <algorithm>
#include <numeric>

#include "core/common/errors.h"

namespace topomorph {

std::optional<PartId> StructureGraph::find_part(std::string_view part_name) const {
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (parts[PartId(i)].name == part_name) return PartId(i);
  return std::nullopt;
}

PartId StructureGraph::part_id(std::string_view part_name) const {
  if (auto id = find_part(part_name)) return *id;
  throw NotFound("shape '" + name + "' has no part '" + std::string(part_name) + "'");
}

std::vector<PartId> StructureGraph::neighbours(PartId p) const {
  std::vector<PartId> out;
  for (const Contact& c : contacts)
    if (c.touches(p) && c.other(p) != p) out.push_back(c.other(p));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<ContactId> StructureGraph::contacts_of(PartId p) const {
  std::vector<ContactId> out;
  for (std::size_t i = 0; i < contacts.size(); ++i)
    if (contacts[ContactId(i)].touches(p)) out.emplace_back(i);
  return out;
}

std::vector<std::vector<PartId>> StructureGraph::connected_components() const {
  // Union-find over contacts; components come out in order of their smallest member.
  std::vector<std::size_t> parent(parts.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Contact& c : contacts) {
    const std::size_t ra = find(c.a.index()), rb = find(c.b.index());
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::vector<std::vector<PartId>> components;
  std::vector<std::size_t> slot(parts.size(), SIZE_MAX);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::size_t r = find(i);
    if (slot[r] == SIZE_MAX) {
      slot[r] = components.size();
      components.emplace_back();
    }
    components[slot[r]].emplace_back(i);
  }
  return components;
}

std::optional<GroupId> StructureGraph::group_of(PartId p) const {
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto& m = groups[GroupId(g)].members;
    if (std::find(m.begin(), m.end(), p) != m.end()) return GroupId(g);
  }
  return std::nullopt;
}

Box3 StructureGraph::bounding_box() const {
  Box3 box;
  for (const Part& p : parts) box.extend(p.bounding_box());
  return box;
}

double StructureGraph::height() const {
  const Box3 box = bounding_box();
  return box.isEmpty() ? 0.0 : box.sizes().z();
}

void StructureGraph::transform(const Affine3& map) {
  for (Part& p : parts) p.transform(map);
  const Mat3 linear = map.linear();
  // Normals of planes transform by the inverse transpose; directions by the linear part.
  const Mat3 normal_map = linear.inverse().transpose();
  for (SymmetryGroup& g : groups) {
    auto& gen = g.generator;
    gen.point = map * gen.point;
    if (gen.normal.norm() > 0) gen.normal = (normal_map * gen.normal).normalized();
    if (gen.axis.norm() > 0) gen.axis = (linear * gen.axis).normalized();
    gen.translation = linear * gen.translation;
  }
}

Affine3 normalization_transform(const StructureGraph& graph) {
  Affine3 map = Affine3::Identity();
  const Box3 box = graph.bounding_box();
  if (box.isEmpty()) return map;
  double size = box.sizes().z();
  if (!(size > 1e-12)) size = box.sizes().maxCoeff();
  if (!(size > 1e-12)) return map;
  const Vec3 bottom_centre{box.center().x(), box.center().y(), box.min().z()};
  map.scale(1.0 / size);
  map.translate(-bottom_centre);
  return map;
}

StructureGraph normalized(const StructureGraph& graph) {
  StructureGraph out = graph;
  out.transform(normalization_transform(graph));
  return out;
}

std::size_t graph_memory_bytes(const StructureGraph& graph) {
  std::size_t bytes = sizeof(StructureGraph) + graph.name.capacity();
  for (const Part& part : graph.parts) {
    bytes += sizeof(Part) + part.name.capacity() + part.mesh_path.capacity() + part.controls().capacity() * sizeof(Vec3) +
             part.surface_samples.capacity() * sizeof(Vec3);
    if (part.mesh)
      bytes += part.mesh->vertices.capacity() * sizeof(Vec3) + part.mesh->faces.capacity() * sizeof(part.mesh->faces[0]);
  }
  for (const Contact& c : graph.contacts)
    bytes += sizeof(Contact) + c.name.capacity() + (c.coords_a.capacity() + c.coords_b.capacity()) * sizeof(PartCoord);
  for (const SymmetryGroup& g : graph.groups) bytes += sizeof(SymmetryGroup) + g.members.capacity() * sizeof(PartId);
  return bytes;
}

}  // namespace topomorph
