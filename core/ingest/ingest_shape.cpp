// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: segmented meshes → structure graph.
#include "core/ingest/ingest_shape.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>

#include "core/common/errors.h"
#include "core/ingest/mesh_check.h"

namespace topomorph {
namespace {

std::string label_of(const PartMesh& p) { return "part '" + p.name + "' (" + p.source + ")"; }

// Vertices (at most `count` of them, evenly strided) and `count` area-proportional samples.
std::vector<Vec3> decision_samples(const TriangleMesh& mesh, std::size_t count) {
  std::vector<Vec3> all = sample_surface(mesh, count);
  const std::size_t v = mesh.vertices.size();
  if (v <= count) return all;
  std::vector<Vec3> out;
  const std::size_t stride = (v + count - 1) / count;
  for (std::size_t k = 0; k < v; k += stride) out.push_back(all[k]);
  out.insert(out.end(), all.begin() + static_cast<std::ptrdiff_t>(v), all.end());
  return out;
}

double longest_principal_extent(const std::vector<Vec3>& samples) {
  const Vec3 c = std::accumulate(samples.begin(), samples.end(), Vec3(Vec3::Zero())) / static_cast<double>(samples.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : samples) cov += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
  const Vec3 axis = pca.eigenvectors().col(2);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& p : samples) {
    lo = std::min(lo, (p - c).dot(axis));
    hi = std::max(hi, (p - c).dot(axis));
  }
  return hi - lo;
}

// A curve's direction: u = 0 at the lower end (z, then x, then y), so results do not depend on the
// skeleton's vertex order.
void orient(CurvePath& path) {
  if (path.closed || path.points.size() < 2) return;
  const Vec3 &a = path.points.front(), &b = path.points.back();
  if (std::tie(b.z(), b.x(), b.y()) < std::tie(a.z(), a.x(), a.y())) std::reverse(path.points.begin(), path.points.end());
}

}  // namespace

Affine3 input_transform(UpAxis up, double scale) {
  TOPOMORPH_CHECK(std::isfinite(scale) && scale > 0.0, "ingest: the scale must be a positive number");
  Affine3 m = Affine3::Identity();
  m.linear() = scale * Mat3::Identity();
  if (up == UpAxis::Y) {
    Mat3 turn;
    turn << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // (x, y, z) → (x, −z, y)
    m.linear() = turn * m.linear();
  }
  return m;
}

const char* to_string(PathMethod method) {
  switch (method) {
    case PathMethod::Skeleton:
      return "skeleton";
    case PathMethod::SkeletonLoop:
      return "skeleton-loop";
    case PathMethod::PrincipalAxis:
      return "principal-axis";
  }
  return "?";
}

IngestResult ingest_shape(const std::string& name, const std::vector<PartMesh>& parts, const IngestOptions& options) {
  if (parts.empty()) throw InvalidInput("shape '" + name + "': no part meshes");
  std::set<std::string> names;
  for (const PartMesh& p : parts) {
    if (p.name.empty()) throw InvalidInput("shape '" + name + "': a part from " + p.source + " has an empty name");
    if (!names.insert(p.name).second) throw InvalidInput("shape '" + name + "': " + label_of(p) + " repeats a part name");
    if (const auto why = unusable_reason(check_mesh(p.mesh)))
      throw InvalidInput("shape '" + name + "': " + label_of(p) + " " + *why);
  }
  Box3 shape_box;
  for (const PartMesh& p : parts) shape_box.extend(p.mesh.bounding_box());
  const double diagonal = (shape_box.max() - shape_box.min()).norm();

  IngestResult result;
  result.graph.name = name;
  IdVector<PartId, std::vector<Vec3>> samples;
  FitSheetOptions sheet_options = options.sheet;
  sheet_options.control_spacing = options.sheet_spacing * diagonal;
  if (options.sheet_outward > 0.0) {
    sheet_options.outward_from = shape_box.center();
    sheet_options.outward_min = options.sheet_outward * diagonal;
  }
  for (const PartMesh& input : parts) {
    const std::vector<Vec3> s = decision_samples(input.mesh, options.samples);
    PartReport report;
    report.name = input.name;
    report.closed_manifold = check_mesh(input.mesh).is_closed_manifold();
    const double extent = longest_principal_extent(s);

    std::optional<CurvePath> path;
    if (!options.use_skeleton) {
      report.fallback = "skeleton turned off";
    } else if (!report.closed_manifold) {
      report.fallback = "mesh is not closed and manifold";
    } else {
      try {
        path = skeleton_path(skeletonize(input.mesh, options.skeleton));
        if (!path)
          report.fallback = "skeleton has no edge";
        else if (!path->closed && path_length(*path) < 0.5 * extent) {
          report.fallback = "skeleton contracted to under half the part's extent";
          path.reset();
        }
      } catch (const InvalidInput& e) {
        report.fallback = e.what();
      }
    }
    if (path) {
      report.path = path->closed ? PathMethod::SkeletonLoop : PathMethod::Skeleton;
    } else {
      path = principal_axis_path(s);
      report.path = PathMethod::PrincipalAxis;
    }
    extend_path_ends(*path, s);
    orient(*path);
    report.path_length = path_length(*path);
    report.measure = report.path == PathMethod::PrincipalAxis ? measure_principal_extents(s)
                                                              : measure_cross_sections(s, *path, options.classify);
    report.kind = classify_part(report.measure, options.classify);

    Part part;
    part.name = input.name;
    try {
      if (report.kind == PartKind::Curve && report.path_length > 0.0)
        part.geometry = fit_curve(*path, options.curve);
      else {
        report.kind = PartKind::Sheet;
        part.geometry = fit_sheet(s, sheet_options);
      }
    } catch (const InvalidInput& e) {
      throw InvalidInput("shape '" + name + "': " + label_of(input) + " cannot be fitted: " + e.what());
    }
    part.mesh = input.mesh;
    part.surface_samples = sample_surface(input.mesh, options.surface_samples);
    result.graph.parts.push_back(std::move(part));
    samples.push_back(s);
    result.parts.push_back(std::move(report));
  }

  DetectContactsResult contacts = detect_contacts(result.graph, samples, diagonal, options.contacts);
  for (Contact& c : contacts.contacts) result.graph.contacts.push_back(std::move(c));
  result.contact_places = std::move(contacts.places);
  for (SymmetryGroup& g : detect_groups(result.graph, samples, diagonal, options.groups))
    result.graph.groups.push_back(std::move(g));
  if (options.contacts.reduce_joints) drop_sibling_joints(result.graph, diagonal, options.contacts);

  // Connectivity: every part must be in the largest piece (ties: the piece with the lowest id).
  const auto pieces = result.graph.connected_components();
  if (pieces.size() > 1) {
    std::size_t main = 0;
    for (std::size_t k = 1; k < pieces.size(); ++k)
      if (pieces[k].size() > pieces[main].size()) main = k;
    std::vector<std::string> loose;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (k == main) continue;
      for (PartId p : pieces[k]) {
        const bool alone = pieces[k].size() == 1;
        const std::string what = alone ? "touches no other part" : "lies apart from the largest connected piece of the shape";
        result.issues.push_back({"part " + std::to_string(p.index()) + " '" + result.graph.parts[p].name + "'", what});
        loose.push_back("'" + result.graph.parts[p].name + "' (" + parts[p.index()].source + ") " + what);
      }
    }
    if (!options.allow_disconnected) {
      std::string message = "shape '" + name + "': not connected (contact tolerance " +
                            std::to_string(options.contacts.tolerance) + " of the diagonal):";
      for (const std::string& l : loose) message += "\n  " + l;
      throw InvalidInput(message);
    }
  }
  return result;
}

}  // namespace topomorph
