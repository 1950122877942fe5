// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a blended part's mesh on demand, and meshes carried between skeletons.
#include "core/blend/reconstruct_part.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/blend/point_implicit.h"
#include "core/common/errors.h"
#include "core/geometry/cgal/surface_reconstruction.h"

namespace topomorph {
namespace {

std::string quoted(std::string_view name) { return "part '" + std::string(name) + "'"; }

const std::vector<Vec3>& controls_of(const PartGeometry& g) {
  return std::visit([](const auto& x) -> const std::vector<Vec3>& { return x.controls(); }, g);
}

// The translation taking `from` onto `to` when they differ by one (within tolerance × diagonal).
std::optional<Vec3> translation_between(const PartGeometry& from, const PartGeometry& to, double tolerance) {
  const auto& a = controls_of(from);
  const auto& b = controls_of(to);
  if (a.size() != b.size() || a.empty()) return std::nullopt;
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) mean += b[i] - a[i];
  mean /= static_cast<double>(a.size());
  const double diagonal = bounding_box(a).diagonal().norm();
  const double limit = tolerance * std::max(diagonal, 1e-12);
  for (std::size_t i = 0; i < a.size(); ++i)
    if ((b[i] - a[i] - mean).norm() > limit) return std::nullopt;
  return mean;
}

TriangleMesh translated(const TriangleMesh& mesh, const Vec3& by) {
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) v += by;
  return out;
}

Vec3 to_vec(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }

// A sheet whose rows along one parameter direction all coincide: 0 = collapsed along u (every
// row i alike, the sheet is a curve along v), 1 = along v, -1 = not collapsed.
int collapsed_direction(const BSplineSheet& s) {
  const double scale = std::max(s.bounding_box().diagonal().norm(), 1e-300);
  double spread_u = 0.0, spread_v = 0.0;
  for (std::size_t i = 0; i < s.count_u(); ++i)
    for (std::size_t j = 0; j < s.count_v(); ++j) {
      spread_u = std::max(spread_u, (s.control(i, j) - s.control(0, j)).norm());
      spread_v = std::max(spread_v, (s.control(i, j) - s.control(i, 0)).norm());
    }
  if (spread_u <= 1e-9 * scale && s.count_u() > 1) return 0;
  if (spread_v <= 1e-9 * scale && s.count_v() > 1) return 1;
  return -1;
}

// The curve of a sheet's controls through the middle of `across` (0: across u, a curve along v).
BSplineCurve middle_row(const BSplineSheet& s, int across) {
  const std::size_t n_across = across == 0 ? s.count_u() : s.count_v();
  const std::size_t n_along = across == 0 ? s.count_v() : s.count_u();
  const double m = 0.5 * static_cast<double>(n_across - 1);
  const auto lo = static_cast<std::size_t>(std::floor(m)), hi = static_cast<std::size_t>(std::ceil(m));
  const double f = m - static_cast<double>(lo);
  std::vector<Vec3> out(n_along);
  for (std::size_t k = 0; k < n_along; ++k) {
    const Vec3& a = across == 0 ? s.control(lo, k) : s.control(k, lo);
    const Vec3& b = across == 0 ? s.control(hi, k) : s.control(k, hi);
    out[k] = (1.0 - f) * a + f * b;
  }
  return BSplineCurve(std::move(out));
}

void check_deform_mesh(std::string_view part, const TriangleMesh& mesh) {
  if (mesh.vertices.empty() || mesh.faces.empty()) throw InvalidInput(quoted(part) + ": mesh to deform is empty");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite()) throw InvalidInput(quoted(part) + ": mesh vertex " + std::to_string(i) + " is not finite");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (std::uint32_t v : mesh.faces[f])
      if (v >= mesh.vertices.size())
        throw InvalidInput(quoted(part) + ": mesh face " + std::to_string(f) + " names vertex " + std::to_string(v));
}

}  // namespace

PartMeshPlan plan_part_mesh(const PartSurfacePair& pair, const PartGeometry& inbetween, double local_t,
                            const ReconstructOptions& options) {
  check_same_skeleton_layout(pair.name(), pair.skeleton(PairSide::Source), "source", inbetween, "in-between");
  if (!std::isfinite(local_t) || local_t < 0.0 || local_t > 1.0)
    throw InvalidInput(quoted(pair.name()) + ": local t " + std::to_string(local_t) + " is outside [0, 1]");
  PartMeshPlan plan;
  const bool has_source = pair.has_mesh(PairSide::Source), has_target = pair.has_mesh(PairSide::Target);
  auto copy_of = [&](PairSide side) -> std::optional<Vec3> {
    if (!options.copy_unchanged) return std::nullopt;
    return translation_between(pair.skeleton(side), inbetween, options.unchanged_tolerance);
  };
  if (has_source && has_target) {
    if (local_t <= 0.0) {
      if (const auto d = copy_of(PairSide::Source)) return {PartMeshMethod::CopySource, *d, 1.0};
      if (options.deform_at_ends) return {PartMeshMethod::DeformSource, Vec3::Zero(), 1.0};
    }
    if (local_t >= 1.0) {
      if (const auto d = copy_of(PairSide::Target)) return {PartMeshMethod::CopyTarget, *d, 1.0};
      if (options.deform_at_ends) return {PartMeshMethod::DeformTarget, Vec3::Zero(), 1.0};
    }
    return plan;
  }
  const PairSide side = has_source ? PairSide::Source : PairSide::Target;
  if (const auto d = copy_of(side))
    return {side == PairSide::Source ? PartMeshMethod::CopySource : PartMeshMethod::CopyTarget, *d, 1.0};
  const double full = pair.stats().extent[static_cast<std::size_t>(side)];
  const double now = skeleton_extent(inbetween);
  plan.thickness_scale = full > 0.0 ? std::min(1.0, now / full) : 1.0;
  if (!(plan.thickness_scale > 1e-6)) return {PartMeshMethod::Empty, Vec3::Zero(), 0.0};
  return plan;
}

RebuiltPoints rebuild_points(const PartSurfacePair& pair, const PartGeometry& inbetween, double t, double thickness_scale) {
  RebuiltPoints out;
  const bool both = pair.has_mesh(PairSide::Source) && pair.has_mesh(PairSide::Target);
  const std::size_t only = pair.has_mesh(PairSide::Source) ? 0 : 1;
  SkeletonFrames frames(inbetween, pair.options().frames);
  if (both)
    frames.align_twist({{&pair.frames(PairSide::Source), 1.0 - t}, {&pair.frames(PairSide::Target), t}});
  else
    frames.align_twist({{&pair.frames(static_cast<PairSide>(only)), 1.0}});
  out.points.reserve(pair.rays().size());
  out.normals.reserve(pair.rays().size());
  std::vector<double> offsets;
  offsets.reserve(pair.rays().size());
  for (const EncodedRay& ray : pair.rays()) {
    double offset;
    Vec3 n;
    if (both) {
      offset = (1.0 - t) * ray.offset[0] + t * ray.offset[1];
      const Vec3 a = to_vec(ray.normal[0]), b = to_vec(ray.normal[1]);
      n = (1.0 - t) * a + t * b;
      if (!(n.norm() > 1e-6)) n = t < 0.5 ? a : b;
    } else {
      offset = thickness_scale * ray.offset[only];
      n = to_vec(ray.normal[only]);
    }
    const SkeletonFrame f = frames.at(ray.u, ray.v);
    const Vec3 dir = f.axes * to_vec(ray.direction).normalized();
    const Vec3 p = f.origin + offset * dir;
    Vec3 normal = (f.axes * n).normalized();
    // The code's normal correction: a normal facing away from its outward ray is the ray.
    if (offset > 0.0 && normal.dot(dir) < 0.0) normal = dir;
    if (!p.allFinite() || !normal.allFinite()) continue;
    out.points.push_back(p);
    out.normals.push_back(normal);
    offsets.push_back(std::abs(offset));
  }
  if (!offsets.empty()) {
    std::nth_element(offsets.begin(), offsets.begin() + static_cast<std::ptrdiff_t>(offsets.size() / 2), offsets.end());
    out.median_offset = offsets[offsets.size() / 2];
  }
  // Spacing of the rebuilt samples: the inputs' area-sample spacing, stretched with the skeleton.
  const auto& s = pair.stats();
  const double extent_now = skeleton_extent(inbetween);
  double area = 0.0, extent = 0.0;
  std::size_t count = 0;
  if (both) {
    area = (1.0 - t) * s.area[0] + t * s.area[1];
    extent = (1.0 - t) * s.extent[0] + t * s.extent[1];
    count = s.area_samples[0] + s.area_samples[1];
  } else {
    area = s.area[only] * thickness_scale * thickness_scale;
    extent = s.extent[only] * thickness_scale;
    count = s.area_samples[only];
  }
  const double stretch = extent > 0.0 ? std::max(1.0, extent_now / extent) : 1.0;
  out.spacing = count > 0 ? std::sqrt(area / static_cast<double>(count)) * stretch : 0.0;
  return out;
}

TriangleMesh reconstruct_part(const PartSurfacePair& pair, const PartGeometry& inbetween, double local_t,
                              const ReconstructOptions& options) {
  TOPOMORPH_CHECK(options.depth >= 1 && options.depth <= 10 && options.facet_size > 0.0 && options.facet_distance > 0.0 &&
                      options.smoothing > 0.0,
                  quoted(pair.name()) + ": reconstruction options out of range (depth 1-10, sizes > 0)");
  const PartMeshPlan plan = plan_part_mesh(pair, inbetween, local_t, options);
  switch (plan.method) {
    case PartMeshMethod::Empty:
      return {};
    case PartMeshMethod::CopySource:
      return translated(*pair.mesh(PairSide::Source), plan.translation);
    case PartMeshMethod::CopyTarget:
      return translated(*pair.mesh(PairSide::Target), plan.translation);
    case PartMeshMethod::DeformSource:
      return deform_part_mesh(*pair.mesh(PairSide::Source), pair.skeleton(PairSide::Source), inbetween, pair.name(),
                              pair.options().frames);
    case PartMeshMethod::DeformTarget:
      return deform_part_mesh(*pair.mesh(PairSide::Target), pair.skeleton(PairSide::Target), inbetween, pair.name(),
                              pair.options().frames);
    case PartMeshMethod::Reconstruct:
      break;
  }
  const RebuiltPoints rebuilt = rebuild_points(pair, inbetween, local_t, plan.thickness_scale);
  if (rebuilt.points.size() < 8) return {};
  const Box3 box = bounding_box(rebuilt.points);
  const double side = box.sizes().maxCoeff();
  if (!(side > 0.0)) return {};
  double cell = 1.1 * side / std::ldexp(1.0, static_cast<int>(options.depth));
  if (rebuilt.median_offset > 0.0) cell = std::min(cell, 0.5 * rebuilt.median_offset);
  SurfaceMeshingCriteria criteria{.facet_angle = options.facet_angle,
                                  .facet_size = std::max(cell, std::min(options.facet_size * cell, 3.0 * rebuilt.median_offset)),
                                  .facet_distance = options.facet_distance * cell};
  if (options.method == SurfaceMethod::Poisson) return poisson_surface(rebuilt.points, rebuilt.normals, criteria);
  const double width = std::max(options.smoothing * cell, rebuilt.spacing);
  // Samples sparser than the cell carry no finer detail: the grid coarsens with them, which also
  // bounds the scatter's work per point (support radius ≤ 6 nodes).
  const double grid_cell = std::max(cell, 0.5 * width);
  const GridImplicit grid = point_implicit(rebuilt.points, rebuilt.normals, {.cell = grid_cell, .width = width});
  // The memory guard may have coarsened the grid; the facet bounds follow its cell. Facets may
  // grow up to facet_size cells where the surface is flat (the distance bound keeps the accuracy
  // elsewhere), but no larger than 3 × the part's half thickness, so a plate's two sides stay apart.
  criteria.facet_size = std::max(grid.cell, std::min(options.facet_size * grid.cell, 3.0 * rebuilt.median_offset));
  criteria.facet_distance = options.facet_distance * grid.cell;
  return mesh_implicit_surface(grid, criteria);
}

std::pair<PartGeometry, PartGeometry> deformation_skeletons(const PartGeometry& old_skeleton, const PartGeometry& new_skeleton) {
  if (const auto* a = std::get_if<BSplineSheet>(&old_skeleton)) {
    const auto& b = std::get<BSplineSheet>(new_skeleton);
    int across = collapsed_direction(b);
    if (across < 0) across = collapsed_direction(*a);
    if (across >= 0) return {middle_row(*a, across), middle_row(b, across)};
  }
  return {old_skeleton, new_skeleton};
}

std::vector<Vec3> deform_points(const std::vector<Vec3>& points, const PartGeometry& old_skeleton,
                                const PartGeometry& new_skeleton, std::string_view part_name,
                                const SkeletonFrameOptions& frame_options) {
  check_same_skeleton_layout(part_name, old_skeleton, "old", new_skeleton, "new");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw InvalidInput(quoted(part_name) + ": point " + std::to_string(i) + " to deform is not finite");
  const auto [from, to] = deformation_skeletons(old_skeleton, new_skeleton);
  SkeletonFrames old_frames(from, frame_options), new_frames(to, frame_options);
  new_frames.align_twist({{&old_frames, 1.0}});
  std::vector<Vec3> out;
  out.reserve(points.size());
  for (const Vec3& v : points) out.push_back(new_frames.decode(old_frames.encode(v)));
  return out;
}

TriangleMesh deform_part_mesh(const TriangleMesh& mesh, const PartGeometry& old_skeleton, const PartGeometry& new_skeleton,
                              std::string_view part_name, const SkeletonFrameOptions& frame_options) {
  check_deform_mesh(part_name, mesh);
  TriangleMesh out;
  out.vertices = deform_points(mesh.vertices, old_skeleton, new_skeleton, part_name, frame_options);
  out.faces = mesh.faces;
  return out;
}

}  // namespace topomorph
