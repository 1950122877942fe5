// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: symmetry kinds and generators estimated from member geometry (ALGORITHM-NOTES,
// "Symmetry groups"; the original's StructureAnalysis::analyzeGroups).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <numeric>

#include "core/common/errors.h"
#include "core/graph/structure_graph.h"

namespace topomorph {
namespace {

// Mean of the midpoints and of the separations of 10 corresponding sample pairs at (t, t).
SymmetryGroup reflection_of(const Part& a, const Part& b) {
  SymmetryGroup g;
  g.kind = SymmetryKind::Reflection;
  Vec3 point = Vec3::Zero(), normal = Vec3::Zero();
  for (int i = 0; i < 10; ++i) {
    const double t = i / 9.0;
    const Vec3 p = a.point(t, t), q = b.point(t, t);
    point += 0.5 * (p + q);
    // Weighted by the separation: where the members meet on the plane (fork blades, stays from one
    // joint) the direction of p - q is noise and must not count as much as a clear separation.
    normal += p - q;
  }
  point /= 10.0;
  if (normal.norm() < 1e-9) normal = a.centre() - b.centre();  // parametrisations run opposite ways
  if (normal.norm() < 1e-12) {
    g.kind = SymmetryKind::Unknown;  // coincident parts: no plane separates them
    normal = Vec3::UnitX();
  }
  g.generator.point = point;
  g.generator.normal = normal.normalized();
  g.generator.order = 2;
  return g;
}

}  // namespace

SymmetryGroup detect_symmetry(const StructureGraph& graph, std::vector<PartId> members) {
  SymmetryGroup g;
  g.members = std::move(members);
  const std::size_t n = g.members.size();
  if (n < 2) return g;
  if (n == 2) {
    SymmetryGroup r = reflection_of(graph.parts[g.members[0]], graph.parts[g.members[1]]);
    r.members = std::move(g.members);
    return r;
  }
  std::vector<Vec3> centres;
  for (PartId p : g.members) centres.push_back(graph.parts[p].centre());
  const Vec3 centroid = std::accumulate(centres.begin(), centres.end(), Vec3(Vec3::Zero())) / static_cast<double>(n);

  // Spacing scale: mean over members of the average distance to the two nearest other centres.
  double spacing = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> d;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) d.push_back((centres[i] - centres[j]).norm());
    std::sort(d.begin(), d.end());
    spacing += 0.5 * (d[0] + d[1]);
  }
  spacing /= static_cast<double>(n);
  double nearest_to_centroid = std::numeric_limits<double>::infinity();
  for (const Vec3& c : centres) nearest_to_centroid = std::min(nearest_to_centroid, (c - centroid).norm());

  Mat3 cov = Mat3::Zero();
  for (const Vec3& c : centres) cov += (c - centroid) * (c - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);  // eigenvalues ascending
  g.generator.point = centroid;
  if (!(spacing > 1e-12)) {
    g.kind = SymmetryKind::Unknown;  // all centres coincide
    return g;
  }
  if (nearest_to_centroid < 0.5 * spacing) {
    g.kind = SymmetryKind::Translation;
    const Vec3 line = pca.eigenvectors().col(2);
    std::vector<double> s;
    for (const Vec3& c : centres) s.push_back((c - centroid).dot(line));
    const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
    g.generator.axis = line;
    g.generator.translation = line * ((*hi - *lo) / static_cast<double>(n - 1));
    g.generator.order = static_cast<int>(n);
  } else {
    g.kind = SymmetryKind::Rotation;
    Vec3 axis = pca.eigenvectors().col(0);
    if (axis.z() < 0) axis = -axis;  // shapes are upright: prefer an upward axis for stable output
    g.generator.axis = axis;
    g.generator.order = static_cast<int>(n);
  }
  return g;
}

void detect_symmetries(StructureGraph& graph) {
  for (SymmetryGroup& g : graph.groups) g = detect_symmetry(graph, g.members);
}

}  // namespace topomorph
