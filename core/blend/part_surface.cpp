// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a part pair's surfaces encoded as rays in their skeletons' frames.
#include "core/blend/part_surface.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/errors.h"
#include "core/geometry/cgal/aabb_mesh.h"

namespace topomorph {
namespace {

std::string quoted(std::string_view name) { return "part '" + std::string(name) + "'"; }

const char* side_name(std::size_t side) { return side == 0 ? "source" : "target"; }

void check_mesh(std::string_view part, std::size_t side, const TriangleMesh& mesh) {
  const std::string who = quoted(part) + ": " + side_name(side) + " mesh";
  if (mesh.vertices.empty() || mesh.faces.empty()) throw InvalidInput(who + " is empty");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite()) throw InvalidInput(who + " vertex " + std::to_string(i) + " is not finite");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (std::uint32_t v : mesh.faces[f])
      if (v >= mesh.vertices.size())
        throw InvalidInput(who + " face " + std::to_string(f) + " names vertex " + std::to_string(v) + " of " +
                           std::to_string(mesh.vertices.size()));
  if (!(mesh.area() > 0.0)) throw InvalidInput(who + " has no area");
}

std::array<float, 3> to_float(const Vec3& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

// Area-weighted vertex normals, flipped with the mesh when it encloses negative volume (faces
// wound inward).
std::vector<Vec3> vertex_normals(const TriangleMesh& mesh, double orientation) {
  std::vector<Vec3> n(mesh.vertices.size(), Vec3::Zero());
  for (const auto& f : mesh.faces) {
    const Vec3 a = (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    for (std::uint32_t v : f) n[v] += a;
  }
  for (auto& x : n) x = x.norm() > 0.0 ? Vec3(orientation * x.normalized()) : Vec3::Zero();
  return n;
}

// One side's samples: vertices (at most max_vertex_samples, evenly strided) then area samples.
struct SideSamples {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;  // world, outward (zero when unknown)
  std::size_t area_samples = 0;
};

// The median distance of a mesh's surface to its skeleton (a curve part's radius, half a sheet
// part's thickness), from a small deterministic sample.
double median_offset(const TriangleMesh& mesh, const SkeletonFrames& frames) {
  std::vector<Vec3> probe = sample_surface(mesh, 256);
  std::vector<double> d;
  d.reserve(probe.size());
  for (const Vec3& p : probe) d.push_back(frames.encode(p).local.norm());
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

SideSamples sample_side(const TriangleMesh& mesh, const SkeletonFrames& frames, const AabbMesh& tree, double orientation,
                        const PartSurfaceOptions& o) {
  const Box3 box = mesh.bounding_box();
  // The reconstruction's cell: depth-d of the part's box, finer for a part thinner than four of
  // those cells across (spokes, thin plates), so its cross-section stays resolved.
  double cell = 1.1 * box.sizes().maxCoeff() / std::ldexp(1.0, static_cast<int>(o.depth));
  const double thin = 0.5 * median_offset(mesh, frames);
  if (thin > 0.0) cell = std::min(cell, thin);
  const double spacing = o.sample_spacing * cell;
  const std::size_t vertex_count = std::min(mesh.vertices.size(), o.max_vertex_samples);
  const double wanted = spacing > 0.0 ? mesh.area() / (spacing * spacing) : 0.0;
  const std::size_t budget = o.max_samples > vertex_count ? o.max_samples - vertex_count : 0;
  const std::size_t floor_count = o.min_samples > vertex_count ? o.min_samples - vertex_count : 0;
  const auto area_count =
      std::min(budget, std::max(floor_count, static_cast<std::size_t>(std::isfinite(wanted) ? std::min(wanted, 1e9) : 0.0)));
  const std::vector<Vec3> all = sample_surface(mesh, area_count);
  const std::vector<Vec3> vn = vertex_normals(mesh, orientation);
  SideSamples s;
  s.points.reserve(vertex_count + area_count);
  s.normals.reserve(vertex_count + area_count);
  const std::size_t v = mesh.vertices.size();
  for (std::size_t k = 0; k < vertex_count; ++k) {
    // Even stride over the vertex list when it is longer than the budget.
    const std::size_t i = vertex_count == v ? k : k * v / vertex_count;
    s.points.push_back(all[i]);
    s.normals.push_back(vn[i]);
  }
  // The face each area sample lies on, for its normal. sample_surface() places its area samples
  // face by face in face order, so a forward walk finds them in O(faces + samples); should a
  // sample not be found ahead, the AABB tree's closest face serves from there on.
  const double scale = std::max(box.diagonal().norm(), 1e-300);
  auto on_face = [&](std::size_t f, const Vec3& q) {
    const auto& face = mesh.faces[f];
    const Vec3 &a = mesh.vertices[face[0]], &b = mesh.vertices[face[1]], &c = mesh.vertices[face[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double n2 = n.squaredNorm();
    if (!(n2 > 0.0) || std::abs(n.dot(q - a)) > 1e-9 * scale * std::sqrt(n2)) return false;
    const double wa = n.dot((b - q).cross(c - q)) / n2, wb = n.dot((c - q).cross(a - q)) / n2;
    return wa >= -1e-9 && wb >= -1e-9 && 1.0 - wa - wb >= -1e-9;
  };
  std::size_t walk = 0;
  bool in_order = true;
  for (std::size_t i = v; i < all.size(); ++i) {
    s.points.push_back(all[i]);
    std::size_t f = walk;
    while (in_order && f < mesh.faces.size() && !on_face(f, all[i])) ++f;
    if (in_order && f < mesh.faces.size()) {
      walk = f;
      s.normals.push_back(orientation * tree.face_normal(static_cast<std::uint32_t>(f)));
    } else {
      in_order = false;
      s.normals.push_back(orientation * tree.face_normal(tree.closest(all[i]).face));
    }
  }
  s.area_samples = all.size() - v;
  return s;
}

}  // namespace

double skeleton_extent(const PartGeometry& skeleton) {
  if (const auto* c = std::get_if<BSplineCurve>(&skeleton)) return c->length();
  return std::sqrt(std::max(0.0, std::get<BSplineSheet>(skeleton).area()));
}

void check_same_skeleton_layout(std::string_view part_name, const PartGeometry& a, std::string_view what_a, const PartGeometry& b,
                                std::string_view what_b) {
  const std::string who = quoted(part_name) + ": ";
  auto kind = [](const PartGeometry& g) { return std::holds_alternative<BSplineCurve>(g) ? "a curve" : "a sheet"; };
  if (a.index() != b.index())
    throw InvalidInput(who + std::string(what_a) + " skeleton is " + kind(a) + " but " + std::string(what_b) + " skeleton is " +
                       kind(b));
  auto grid = [](const PartGeometry& g) -> std::pair<std::size_t, std::size_t> {
    if (const auto* c = std::get_if<BSplineCurve>(&g)) return {c->control_count(), 1};
    const auto& s = std::get<BSplineSheet>(g);
    return {s.count_u(), s.count_v()};
  };
  const auto ga = grid(a), gb = grid(b);
  if (ga != gb) {
    auto text = [](std::pair<std::size_t, std::size_t> g) {
      return g.second == 1 ? std::to_string(g.first) : std::to_string(g.first) + " x " + std::to_string(g.second);
    };
    throw InvalidInput(who + std::string(what_a) + " skeleton has " + text(ga) + " controls but " + std::string(what_b) +
                       " skeleton has " + text(gb));
  }
  auto check_finite = [&](const PartGeometry& g, std::string_view what) {
    const auto& controls = std::visit([](const auto& x) -> const std::vector<Vec3>& { return x.controls(); }, g);
    TOPOMORPH_CHECK(!controls.empty(), who + std::string(what) + " skeleton has no controls");
    for (std::size_t i = 0; i < controls.size(); ++i)
      if (!controls[i].allFinite())
        throw InvalidInput(who + std::string(what) + " skeleton control " + std::to_string(i) + " is not finite");
  };
  check_finite(a, what_a);
  check_finite(b, what_b);
}

std::size_t PartSurfacePair::memory_bytes() const {
  std::size_t bytes = sizeof(*this) + rays_.capacity() * sizeof(EncodedRay) + name_.capacity();
  for (const auto& m : meshes_)
    if (m) bytes += m->vertices.capacity() * sizeof(Vec3) + m->faces.capacity() * sizeof(m->faces[0]);
  for (const auto& f : frames_) {
    const std::size_t n = f.kind() == PartKind::Curve ? f.samples() : f.samples() * f.samples();
    bytes += n * (sizeof(Vec3) + sizeof(Eigen::Quaterniond));
  }
  return bytes;
}

PartSurfacePair prepare_part_surface(std::string_view part_name, const PartGeometry& source_skeleton,
                                     const TriangleMesh* source_mesh, const PartGeometry& target_skeleton,
                                     const TriangleMesh* target_mesh, const PartSurfaceOptions& options) {
  check_same_skeleton_layout(part_name, source_skeleton, "source", target_skeleton, "target");
  if (source_mesh == nullptr && target_mesh == nullptr)
    throw InvalidInput(quoted(part_name) + ": neither a source nor a target mesh");
  TOPOMORPH_CHECK(options.sample_spacing > 0.0 && options.depth >= 1 && options.depth <= 12 && options.max_samples >= 1,
                  quoted(part_name) + ": surface sampling options out of range (depth 1-12, spacing > 0, max_samples ≥ 1)");
  const std::array<const TriangleMesh*, 2> given{source_mesh, target_mesh};
  for (std::size_t side = 0; side < 2; ++side)
    if (given[side] != nullptr) check_mesh(part_name, side, *given[side]);

  PartSurfacePair pair;
  pair.name_ = std::string(part_name);
  pair.options_ = options;
  pair.skeletons_ = {source_skeleton, target_skeleton};
  pair.frames_[0] = SkeletonFrames(source_skeleton, options.frames);
  pair.frames_[1] = SkeletonFrames(target_skeleton, options.frames);
  // The target's curve frames twist to follow the source's, so a flat bar's sides correspond.
  if (source_mesh != nullptr && target_mesh != nullptr) pair.frames_[1].align_twist({{&pair.frames_[0], 1.0}});

  std::array<std::optional<AabbMesh>, 2> trees;
  std::array<double, 2> orientation{1.0, 1.0};
  std::array<SideSamples, 2> samples;
  for (std::size_t side = 0; side < 2; ++side) {
    pair.stats_.extent[side] = skeleton_extent(pair.skeletons_[side]);
    if (given[side] == nullptr) continue;
    pair.meshes_[side] = *given[side];
    trees[side].emplace(*given[side]);
    orientation[side] = given[side]->signed_volume() < 0.0 ? -1.0 : 1.0;
    samples[side] = sample_side(*given[side], pair.frames_[side], *trees[side], orientation[side], options);
    pair.stats_.area[side] = given[side]->area();
    pair.stats_.samples[side] = samples[side].points.size();
    pair.stats_.area_samples[side] = samples[side].area_samples;
  }

  pair.rays_.reserve(samples[0].points.size() + samples[1].points.size());
  for (std::size_t side = 0; side < 2; ++side) {
    const std::size_t other = 1 - side;
    const SkeletonFrames& own = pair.frames_[side];
    for (std::size_t k = 0; k < samples[side].points.size(); ++k) {
      const Vec3& p = samples[side].points[k];
      const SkeletonCoord c = own.encode(p);
      const SkeletonFrame frame = own.at(c.u, c.v);
      EncodedRay ray;
      ray.u = c.u;
      ray.v = c.v;
      ray.sampled = static_cast<PairSide>(side);
      const double length = c.local.norm();
      Vec3 normal_local = frame.axes.transpose() * samples[side].normals[k];
      // A sample on the skeleton itself leaves along its surface normal.
      const Vec3 dir =
          length > 0.0 ? Vec3(c.local / length) : (normal_local.norm() > 0.0 ? Vec3(normal_local.normalized()) : Vec3::UnitZ());
      if (!(normal_local.norm() > 0.0)) normal_local = dir;
      ray.direction = to_float(dir);
      ray.offset[side] = length;
      ray.normal[side] = to_float(normal_local.normalized());
      if (trees[other]) {
        const SkeletonFrame there = pair.frames_[other].at(c.u, c.v);
        const Vec3 world = there.axes * dir;
        Vec3 n_other;
        if (const auto hit = trees[other]->first_hit(there.origin, world)) {
          ray.offset[other] = hit->distance;
          n_other = orientation[other] * trees[other]->face_normal(hit->face);
        } else if (const auto back = trees[other]->first_hit(there.origin, -world)) {
          ray.offset[other] = -back->distance;
          n_other = orientation[other] * trees[other]->face_normal(back->face);
          ++pair.stats_.backward_hits;
        } else {
          ray.offset[other] = length;
          n_other = there.axes * normal_local.normalized();
          ++pair.stats_.misses;
        }
        ray.normal[other] = to_float(there.axes.transpose() * n_other);
      }
      pair.rays_.push_back(ray);
    }
  }
  return pair;
}

}  // namespace topomorph
