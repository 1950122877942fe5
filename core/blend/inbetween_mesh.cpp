// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the meshes of one in-between.
#include "core/blend/inbetween_mesh.h"

#include <algorithm>
#include <string>
#include <utility>

#include "core/common/errors.h"

namespace topomorph {
namespace {

std::string quoted(const std::string& name) { return "part '" + name + "'"; }

const std::vector<Vec3>& controls_of(const PartGeometry& g) {
  return std::visit([](const auto& x) -> const std::vector<Vec3>& { return x.controls(); }, g);
}

// The input mesh of one side of a node, or an error naming the part and its shape.
const TriangleMesh& input_mesh(const StructureGraph& shape, PartId part, const std::string& node) {
  TOPOMORPH_CHECK(part.is_valid() && part.index() < shape.part_count(), quoted(node) + ": no input part on that side");
  const Part& p = shape.parts[part];
  if (!p.mesh || p.mesh->faces.empty())
    throw InvalidInput(quoted(p.name) + " of shape '" + shape.name + "' has no mesh (in-between part '" + node + "')");
  return *p.mesh;
}

// True when `now` is `input` under `map`, control by control, within tolerance × now's diagonal.
bool placed_as(const PartGeometry& input, const Affine3& map, const PartGeometry& now, double tolerance) {
  if (input.index() != now.index()) return false;
  const auto& a = controls_of(input);
  const auto& b = controls_of(now);
  if (a.size() != b.size() || a.empty()) return false;
  if (const auto* sa = std::get_if<BSplineSheet>(&input)) {
    const auto& sb = std::get<BSplineSheet>(now);
    if (sa->count_u() != sb.count_u()) return false;
  }
  const double limit = tolerance * std::max(bounding_box(b).diagonal().norm(), 1e-12);
  for (std::size_t i = 0; i < a.size(); ++i)
    if ((map * a[i] - b[i]).norm() > limit) return false;
  return true;
}

TriangleMesh moved(const TriangleMesh& mesh, const Affine3& map) {
  TriangleMesh out = mesh;
  out.transform(map);
  if (map.linear().determinant() < 0.0)
    for (auto& f : out.faces) std::swap(f[1], f[2]);
  return out;
}

}  // namespace

const char* to_string(InBetweenPartMesh how) {
  switch (how) {
    case InBetweenPartMesh::MovedSource:
      return "moved source";
    case InBetweenPartMesh::MovedTarget:
      return "moved target";
    case InBetweenPartMesh::ScaledSource:
      return "scaled source";
    case InBetweenPartMesh::ScaledTarget:
      return "scaled target";
    case InBetweenPartMesh::Deformed:
      return "deformed";
    case InBetweenPartMesh::Reconstructed:
      return "reconstructed";
  }
  return "unknown";
}

std::size_t BlendSurfaces::prepared_count() const {
  return static_cast<std::size_t>(std::count_if(pairs_.begin(), pairs_.end(), [](const auto& p) { return p.has_value(); }));
}

std::size_t BlendSurfaces::memory_bytes() const {
  std::size_t bytes = pairs_.capacity() * sizeof(pairs_[0]);
  for (const auto& p : pairs_)
    if (p) bytes += p->memory_bytes();
  return bytes;
}

std::vector<BlendNodeId> nodes_to_reconstruct(const BlendPlan& plan, const InBetween& inbetween) {
  TOPOMORPH_CHECK(inbetween.nodes.size() == inbetween.graph.part_count() && inbetween.phases.size() == inbetween.nodes.size(),
                  "in-between '" + inbetween.graph.name + "' lists " + std::to_string(inbetween.nodes.size()) + " nodes and " +
                      std::to_string(inbetween.phases.size()) + " phases for " + std::to_string(inbetween.graph.part_count()) +
                      " parts");
  std::vector<BlendNodeId> out;
  for (std::size_t i = 0; i < inbetween.nodes.size(); ++i) {
    const BlendNodeId n = inbetween.nodes[i];
    TOPOMORPH_CHECK(n.index() < plan.graph().nodes.size(), quoted(inbetween.graph.parts[PartId(i)].name) + ": node " +
                                                               std::to_string(n.index()) + " is not in the plan");
    if (inbetween.phases[i] == PartPhase::Blending && is_blended_role(plan.graph().nodes[n].role)) out.push_back(n);
  }
  return out;
}

std::vector<BlendNodeId> blended_nodes(const BlendPlan& plan) {
  std::vector<BlendNodeId> out;
  for (BlendNodeId n : plan.graph().nodes.ids())
    if (is_blended_role(plan.graph().nodes[n].role) && plan.graph().nodes[n].pair) out.push_back(n);
  return out;
}

BlendSurfaces prepare_blend_surfaces(const BlendPlan& plan, std::span<const BlendNodeId> nodes,
                                     const PartSurfaceOptions& options) {
  const AugmentedGraph& g = plan.graph();
  BlendSurfaces out;
  out.pairs_.resize(g.nodes.size());
  for (BlendNodeId n : nodes) {
    if (n.index() >= g.nodes.size()) throw NotFound("blend node " + std::to_string(n.index()) + " is not in the plan");
    if (out.pairs_[n.index()]) continue;
    const AugmentedNode& node = g.nodes[n];
    if (!is_blended_role(node.role) || !node.pair) continue;
    const TriangleMesh& source = input_mesh(plan.source(), node.source_part, node.name);
    const TriangleMesh& target = input_mesh(plan.target(), node.target_part, node.name);
    out.pairs_[n.index()] = prepare_part_surface(node.name, node.pair->source, &source, node.pair->target, &target, options);
  }
  return out;
}

InBetweenPartResult mesh_inbetween_part(const BlendPlan& plan, const BlendSurfaces& surfaces, const InBetween& inbetween,
                                        std::size_t part, const InBetweenMeshOptions& options) {
  const std::size_t count = inbetween.graph.part_count();
  TOPOMORPH_CHECK(part < count, "in-between '" + inbetween.graph.name + "' has no part " + std::to_string(part));
  TOPOMORPH_CHECK(inbetween.nodes.size() == count && inbetween.phases.size() == count && inbetween.placement.size() == count,
                  "in-between '" + inbetween.graph.name + "' does not list a node, phase and placement per part");
  const Part& now = inbetween.graph.parts[PartId(part)];
  const BlendNodeId n = inbetween.nodes[part];
  const AugmentedGraph& g = plan.graph();
  if (n.index() >= g.nodes.size() || inbetween.local_t.size() != g.nodes.size())
    throw InvalidInput(quoted(now.name) + ": the in-between does not fit the plan (node " + std::to_string(n.index()) + " of " +
                       std::to_string(g.nodes.size()) + ")");
  for (std::size_t i = 0; i < now.control_count(); ++i)
    if (!now.controls()[i].allFinite())
      throw InvalidInput(quoted(now.name) + ": control " + std::to_string(i) + " is not finite");
  const AugmentedNode& node = g.nodes[n];
  const Affine3& placement = inbetween.placement[part];
  const PartPhase phase = inbetween.phases[part];
  const bool blended = is_blended_role(node.role);

  if (phase == PartPhase::Blending && blended) {
    const PartSurfacePair* pair = surfaces.find(n);
    if (pair == nullptr) throw InvalidInput(quoted(now.name) + ": its surfaces were not prepared (prepare_blend_surfaces)");
    PartGeometry unplaced = now.geometry;
    const Affine3 back(placement.inverse());
    std::visit([&](auto& x) { x.transform(back); }, unplaced);
    const TriangleMesh m = reconstruct_part(*pair, unplaced, inbetween.local_t[n], options.reconstruct);
    return {moved(m, placement), InBetweenPartMesh::Reconstructed};
  }
  // A pure state, or a growing / shrinking part: its input part under its placement.
  const bool from_source = phase == PartPhase::Source || (phase == PartPhase::Blending && node.role == NodeRole::Shrink);
  const std::optional<PartGeometry>& input = from_source ? node.before : node.after;
  if (!input) throw InvalidInput(quoted(now.name) + ": no " + (from_source ? "source" : "target") + " state for its phase");
  const TriangleMesh& mesh = from_source ? input_mesh(plan.source(), node.source_part, node.name)
                                         : input_mesh(plan.target(), node.target_part, node.name);
  if (placed_as(*input, placement, now.geometry, options.placement_tolerance)) {
    const InBetweenPartMesh how = phase == PartPhase::Blending
                                      ? (from_source ? InBetweenPartMesh::ScaledSource : InBetweenPartMesh::ScaledTarget)
                                      : (from_source ? InBetweenPartMesh::MovedSource : InBetweenPartMesh::MovedTarget);
    return {moved(mesh, placement), how};
  }
  return {deform_part_mesh(mesh, *input, now.geometry, now.name), InBetweenPartMesh::Deformed};
}

std::vector<InBetweenPartResult> mesh_inbetween(const BlendPlan& plan, const BlendSurfaces& surfaces, const InBetween& inbetween,
                                                const InBetweenMeshOptions& options) {
  std::vector<InBetweenPartResult> out;
  out.reserve(inbetween.graph.part_count());
  for (std::size_t i = 0; i < inbetween.graph.part_count(); ++i)
    out.push_back(mesh_inbetween_part(plan, surfaces, inbetween, i, options));
  return out;
}

TriangleMesh merge_meshes(std::span<const TriangleMesh> meshes) {
  TriangleMesh out;
  std::size_t vertices = 0, faces = 0;
  for (const TriangleMesh& m : meshes) {
    vertices += m.vertices.size();
    faces += m.faces.size();
  }
  TOPOMORPH_CHECK(vertices < (std::size_t{1} << 32), "merged mesh has more vertices than 32-bit face indices address");
  out.vertices.reserve(vertices);
  out.faces.reserve(faces);
  for (const TriangleMesh& m : meshes) {
    const auto offset = static_cast<std::uint32_t>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const auto& f : m.faces) out.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  }
  return out;
}

}  // namespace topomorph
