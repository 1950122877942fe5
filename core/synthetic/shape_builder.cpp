// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the assembly step the category generators share.
#include "core/synthetic/shape_builder.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "core/common/errors.h"
#include "core/geometry/bspline_basis.h"
#include "core/graph/validate.h"
#include "core/synthetic/plate_mesh.h"
#include "core/synthetic/spline_shapes.h"
#include "core/synthetic/tube_mesh.h"

namespace topomorph::detail {
namespace {

constexpr double kEdge = 1e-9;  // a coordinate this close to 0 or 1 is on the end / edge

std::string part_name(std::size_t index) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "p%02zu", index);
  return buffer;
}

// Moves `controls` (count n, stride `stride`, offset `offset`) so that the spline point at t moves by
// exactly d. Ends get a linear falloff over the Greville abscissae (Σ N_i g_i = t, so straight stays
// straight and the far end is untouched); interior points the least-norm change Δc_k = w_k d / Σ w².
void displace_1d(std::vector<Vec3>& controls, std::size_t n, std::size_t stride, std::size_t offset, double t, const Vec3& d) {
  if (t <= kEdge || t >= 1.0 - kEdge) {
    const std::vector<double> g = greville_abscissae(n);
    for (std::size_t i = 0; i < n; ++i) controls[offset + i * stride] += d * (t <= kEdge ? 1.0 - g[i] : g[i]);
    return;
  }
  const BasisAtParameter b = clamped_basis(n, t);
  double s = 0.0;
  for (std::size_t k = 0; k < b.count; ++k) s += b.weight[k] * b.weight[k];
  for (std::size_t k = 0; k < b.count; ++k) controls[offset + (b.first + k) * stride] += d * (b.weight[k] / s);
}

void displace(Part& part, PartCoord at, const Vec3& d) {
  if (part.is_curve()) {
    auto& c = part.curve().controls();
    displace_1d(c, c.size(), 1, 0, at.u, d);
    return;
  }
  BSplineSheet& sheet = part.sheet();
  auto& c = sheet.controls();
  const std::size_t nu = sheet.count_u(), nv = sheet.count_v();
  const bool edge_u = at.u <= kEdge || at.u >= 1.0 - kEdge, edge_v = at.v <= kEdge || at.v >= 1.0 - kEdge;
  if (edge_u && !edge_v) {
    // The whole edge row moves with a falloff across u: a flat sheet stays flat.
    for (std::size_t j = 0; j < nv; ++j) displace_1d(c, nu, nv, j, at.u, d);
    return;
  }
  if (edge_v && !edge_u) {
    for (std::size_t i = 0; i < nu; ++i) displace_1d(c, nv, 1, i * nv, at.v, d);
    return;
  }
  const BasisAtParameter bu = clamped_basis(nu, at.u), bv = clamped_basis(nv, at.v);
  double s = 0.0;
  for (std::size_t a = 0; a < bu.count; ++a)
    for (std::size_t b = 0; b < bv.count; ++b) s += std::pow(bu.weight[a] * bv.weight[b], 2);
  for (std::size_t a = 0; a < bu.count; ++a)
    for (std::size_t b = 0; b < bv.count; ++b) c[(bu.first + a) * nv + bv.first + b] += d * (bu.weight[a] * bv.weight[b] / s);
}

PartCoord closest_coord(const Part& part, const Vec3& p) {
  if (part.is_curve()) return {part.curve().closest_parameter(p), 0.0};
  const Vec2 uv = part.sheet().closest_parameter(p);
  return {uv.x(), uv.y()};
}

}  // namespace

PartId ShapeBuilder::curve(std::string label, BSplineCurve curve, double radius, double end_taper) {
  const std::size_t index = graph_.parts.size();
  size_.push_back(radius);
  taper_.push_back(end_taper);
  labels_.push_back(std::move(label));
  return graph_.parts.push_back(
      Part{.name = part_name(index), .geometry = std::move(curve), .mesh_path = {}, .mesh = {}, .surface_samples = {}});
}

PartId ShapeBuilder::sheet(std::string label, BSplineSheet sheet, double thickness) {
  const std::size_t index = graph_.parts.size();
  size_.push_back(thickness);
  taper_.push_back(0.0);
  labels_.push_back(std::move(label));
  return graph_.parts.push_back(
      Part{.name = part_name(index), .geometry = std::move(sheet), .mesh_path = {}, .mesh = {}, .surface_samples = {}});
}

void ShapeBuilder::attach(PartId fixed, PartId moving, PartCoord on_moving, bool line) {
  TOPOMORPH_CHECK(graph_.parts.contains(fixed) && graph_.parts.contains(moving) && fixed != moving,
                  graph_.name + ": attach needs two distinct existing parts");
  attachments_.push_back({fixed, moving, on_moving, line});
}

void ShapeBuilder::group(std::vector<PartId> members, SymmetryKind expected) {
  groups_.push_back({std::move(members), expected});
}

GeneratedShape ShapeBuilder::finish(const ShapeOptions& options, Rng& rng) {
  TOPOMORPH_CHECK(std::isfinite(options.noise) && options.noise >= 0.0,
                  graph_.name + ": ShapeOptions::noise must be a finite length >= 0");
  GeneratedShape out;
  // The turn is drawn before the noise, so the exact and the noisy variant of a seed agree on it.
  out.turned = options.random_turns && rng.chance(0.5);
  StructureGraph& g = graph_;
  if (!options.exact) {
    const double sigma = options.noise / std::sqrt(3.0);
    for (Part& part : g.parts)
      for (Vec3& c : part.controls()) c += sigma * Vec3(rng.normal(), rng.normal(), rng.normal());
  }

  std::map<std::string, int> pair_count;
  for (const Attachment& a : attachments_) {
    Part& moving = g.parts[a.moving];
    const Part& fixed = g.parts[a.fixed];
    const Vec3 p = moving.point(a.on_moving.u, a.on_moving.v);
    const PartCoord on_fixed = closest_coord(fixed, p);
    displace(moving, a.on_moving, fixed.point(on_fixed.u, on_fixed.v) - p);
    Contact c;
    // Two contacts between one pair (an armrest on the seat at both ends) get distinct names.
    c.name = fixed.name + " : " + moving.name;
    if (const int n = ++pair_count[c.name]; n > 1) c.name += " #" + std::to_string(n);
    c.a = a.fixed;
    c.b = a.moving;
    if (!a.line) {
      c.kind = ContactKind::Point;
      c.coords_a = {on_fixed};
      c.coords_b = {a.on_moving};
    } else {
      // Five coordinates along the moving edge (the given coordinate in the middle), and the
      // closest points on the fixed part; the middle one represents the contact.
      c.kind = ContactKind::Line;
      const bool along_v = moving.is_curve() ? false : (a.on_moving.u <= kEdge || a.on_moving.u >= 1.0 - kEdge);
      for (int k = -2; k <= 2; ++k) {
        PartCoord m = a.on_moving;
        const double t = k == 0 ? (along_v ? m.v : m.u) : std::clamp((along_v ? m.v : m.u) + 0.2 * k, 0.0, 1.0);
        (along_v ? m.v : m.u) = t;
        c.coords_b.push_back(m);
        c.coords_a.push_back(k == 0 ? on_fixed : closest_coord(fixed, moving.point(m.u, m.v)));
      }
    }
    g.contacts.push_back(std::move(c));
  }
  // Every snap must still hold after the later ones (a generator that declared them out of order
  // would break an earlier contact).
  for (const Contact& c : g.contacts) {
    const double gap =
        (g.parts[c.a].point(c.middle_a().u, c.middle_a().v) - g.parts[c.b].point(c.middle_b().u, c.middle_b().v)).norm();
    TOPOMORPH_CHECK(gap < 1e-5, g.name + ": contact '" + c.name + "' has a gap of " + std::to_string(gap) + " m (generator bug)");
  }

  if (out.turned) {
    Affine3 turn = Affine3::Identity();
    turn.linear() = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
    for (Part& part : g.parts) part.transform(turn);
  }
  for (const PlannedGroup& planned : groups_) {
    SymmetryGroup group = detect_symmetry(g, planned.members);
    TOPOMORPH_CHECK(group.kind == planned.expected, g.name + ": a group of " + std::to_string(planned.members.size()) +
                                                        " parts (" + labels_[planned.members.front()] + ", ...) is detected as " +
                                                        to_string(group.kind) + ", built as " + to_string(planned.expected));
    g.groups.push_back(std::move(group));
  }
  for (PartId p : g.parts.ids()) {
    Part& part = g.parts[p];
    part.mesh = part.is_curve() ? tube_mesh(part.curve(), {.radius = size_[p.index()], .end_taper = taper_[p.index()]})
                                : plate_mesh(part.sheet(), {.thickness = size_[p.index()]});
  }
  if (const auto issues = validate(g); !issues.empty())
    throw InvalidInput(g.name + ": generated an invalid graph: " + issues.front().text());
  TOPOMORPH_CHECK(g.connected_components().size() == 1, g.name + ": generated a disconnected graph (generator bug)");
  out.graph = std::move(g);
  out.labels = std::move(labels_);
  return out;
}

std::vector<Vec3> mirror_x(const std::vector<Vec3>& points) { return mapped(points, reflection(Vec3::Zero(), Vec3::UnitX())); }
std::vector<Vec3> mirror_y(const std::vector<Vec3>& points) { return mapped(points, reflection(Vec3::Zero(), Vec3::UnitY())); }

BSplineCurve mapped_curve(const BSplineCurve& curve, const Affine3& map) { return BSplineCurve(mapped(curve.controls(), map)); }
BSplineSheet mapped_sheet(const BSplineSheet& sheet, const Affine3& map) {
  return BSplineSheet(sheet.count_u(), sheet.count_v(), mapped(sheet.controls(), map));
}

}  // namespace topomorph::detail
